# Test suite: one GoogleTest executable per module folder, plus CLI error-path tests.
include(GoogleTest)
set(PLIANT_TEST_DATA ${CMAKE_CURRENT_SOURCE_DIR}/data)
set(PLIANT_SOURCE_ROOT ${PROJECT_SOURCE_DIR})

# pliant_gtest(NAME DIR LIBS...) — one GoogleTest executable from tests/DIR/*.cpp, our warnings,
# the data/source paths as definitions, and its tests discovered into ctest.
function(pliant_gtest name dir)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/*.cpp)
  add_executable(${name} ${sources})
  target_link_libraries(${name} PRIVATE ${ARGN} GTest::gtest_main)
  target_compile_options(${name} PRIVATE ${PLIANT_WARNINGS})
  target_compile_definitions(${name} PRIVATE PLIANT_TEST_DATA="${PLIANT_TEST_DATA}" PLIANT_SOURCE_ROOT="${PLIANT_SOURCE_ROOT}")
endfunction()

# pliant_expect_error(TEST PROGRAM WORKDIR REGEX ARGS ... [KEEP FILE]) — run the program target with
# ARGS and require a non-zero exit and exactly one stderr line matching REGEX (cli/expect_error.cmake);
# KEEP names a file the failing run must leave untouched.
function(pliant_expect_error test program workdir regex)
  cmake_parse_arguments(A "" "KEEP" "ARGS" ${ARGN})
  string(REPLACE ";" "|" joined "${A_ARGS}")
  add_test(NAME ${test}
    COMMAND ${CMAKE_COMMAND} -DPLIANT=$<TARGET_FILE:${program}> "-DARGS=${joined}" "-DREGEX=${regex}"
            -DKEEP=${A_KEEP} -DWORKDIR=${workdir} -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.cmake)
endfunction()

pliant_gtest(pliant_core_tests core pliant::core fcl nlohmann_json::nlohmann_json yaml-cpp)
gtest_discover_tests(pliant_core_tests DISCOVERY_TIMEOUT 60)

pliant_gtest(pliant_planner_tests planners pliant::planners pliant::sim_validator ${OMPL_LIBRARIES})
# white-box tests of the OMPL planners include planners/src headers
target_include_directories(pliant_planner_tests SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
gtest_discover_tests(pliant_planner_tests DISCOVERY_TIMEOUT 60)

# Bullet replay and the validator service (tests/sim_validator).
pliant_gtest(pliant_sim_validator_tests sim_validator pliant::sim_validator pliant::validator_client
  nlohmann_json::nlohmann_json)
add_dependencies(pliant_sim_validator_tests pliant pliant-validator)
target_compile_definitions(pliant_sim_validator_tests PRIVATE
  PLIANT_SIM_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/data"
  PLIANT_VALIDATOR_EXE="$<TARGET_FILE:pliant-validator>" PLIANT_CLI_EXE="$<TARGET_FILE:pliant>")
gtest_discover_tests(pliant_sim_validator_tests DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/cli.cmake)

# CLI behaviour: every bad input gives one error line and a non-zero exit (tests/cli/cases.cmake).
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cases.cmake)

if(PLIANT_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
  foreach(bench bench_cost bench_sdf bench_voxelize)
    add_executable(${bench} bench/${bench}.cpp)
    target_link_libraries(${bench} PRIVATE pliant::core fcl benchmark::benchmark)
    target_compile_options(${bench} PRIVATE ${PLIANT_WARNINGS})
    target_compile_definitions(${bench} PRIVATE PLIANT_SOURCE_ROOT="${PLIANT_SOURCE_ROOT}")
  endforeach()
endif()

# find_package(pliant) from an installed tree (builds a small downstream project).
add_test(NAME install.find_package
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${CMAKE_CURRENT_SOURCE_DIR}/consumer
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/consumer_work -P ${CMAKE_CURRENT_SOURCE_DIR}/consumer/run.cmake)
set_tests_properties(install.find_package PROPERTIES TIMEOUT 300)

# Bullet replay cost vs Eq. 1 (issue 5; docs/benchmarks.md).
if(PLIANT_BUILD_BENCHMARKS)
  add_executable(bench_validator bench/bench_validator.cpp)
  target_link_libraries(bench_validator PRIVATE pliant::sim_validator benchmark::benchmark)
  target_compile_options(bench_validator PRIVATE ${PLIANT_WARNINGS})
endif()
