# A downstream project: proves `find_package(pliant)` works from an installed tree.
cmake_minimum_required(VERSION 3.22)
project(pliant_consumer CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(pliant 0.1 REQUIRED)
add_executable(consumer main.cpp)
target_link_libraries(consumer PRIVATE pliant::core pliant::planners pliant::sim_validator)
