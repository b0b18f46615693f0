# pliant::planners — planner implementations registered by name in pliant::core's registry.
pliant_add_library(pliant_planners planners)
# OMPL 1.5.2 has no CMake target: its headers stay private to this library (only src/ includes
# them), and its libraries are linked privately (boost serialization/filesystem/system come with
# OMPL_LIBRARIES, see tools/deps.sh).
target_include_directories(pliant_planners SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
target_link_libraries(pliant_planners PUBLIC pliant::core PRIVATE ${OMPL_LIBRARIES})
