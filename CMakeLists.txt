# pliant — motion planning through and with deformable objects without physical simulation.
cmake_minimum_required(VERSION 3.22)
project(pliant VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(PLIANT_BUILD_TESTS "Build the test suite" ON)
option(PLIANT_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

# Dependencies (Debian bookworm packages; see docs/architecture.md). No -march=native: libfcl is
# built for 16-byte Eigen alignment and AVX-512 would change its ABI. SIMD lives in its own TU.
find_package(Threads REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(fcl 0.7 REQUIRED)
find_package(assimp REQUIRED)
find_package(ompl REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(ZLIB REQUIRED)
find_package(CLI11 REQUIRED)
# sim_validator only: Bullet in double precision (bullet-float64), gRPC + Protobuf for the service.
find_package(PkgConfig REQUIRED)
pkg_check_modules(BULLET64 REQUIRED bullet-float64)
find_package(Protobuf REQUIRED)
find_package(gRPC CONFIG REQUIRED)

# Our own code is -Wall -Wextra clean; third-party headers are included as SYSTEM by their targets.
set(PLIANT_WARNINGS -Wall -Wextra -Wpedantic -Wno-deprecated-copy -Wno-class-memaccess)

include(cmake/PliantLibrary.cmake)
add_subdirectory(core)
add_subdirectory(planners)
add_subdirectory(sim_validator)
add_subdirectory(tools)

if(PLIANT_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

# --- install + find_package(pliant) export -------------------------------------------------------
install(EXPORT pliantTargets NAMESPACE pliant:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pliant)
configure_package_config_file(cmake/pliantConfig.cmake.in ${CMAKE_CURRENT_BINARY_DIR}/pliantConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pliant)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/pliantConfigVersion.cmake
  COMPATIBILITY SameMajorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/pliantConfig.cmake ${CMAKE_CURRENT_BINARY_DIR}/pliantConfigVersion.cmake
  DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/pliant)
install(DIRECTORY assets configs DESTINATION ${CMAKE_INSTALL_DATADIR}/pliant)
