# tools/ — the `pliant` command line (pliant::tools is the executable target `pliant`).
add_executable(pliant pliant/main.cpp pliant/commands.cpp pliant/plot.cpp pliant/bench.cpp pliant/validate.cpp
  pliant/calibrate.cpp pliant/calibration_plots.cpp pliant/local_replay.cpp pliant/pipeline.cpp
  pliant/pipeline_report.cpp)
add_executable(pliant::tools ALIAS pliant)
target_compile_options(pliant PRIVATE ${PLIANT_WARNINGS})
target_compile_definitions(pliant PRIVATE PLIANT_VERSION="${PROJECT_VERSION}"
  PLIANT_CONFIG_DIR="${PROJECT_SOURCE_DIR}/configs")
target_link_libraries(pliant PRIVATE pliant::core pliant::planners CLI11::CLI11 nlohmann_json::nlohmann_json)
# calibrate replays in-process (forked children) and plan checks calibrations against the validator's settings
target_link_libraries(pliant PRIVATE pliant::validator_client pliant::sim_validator)
install(TARGETS pliant EXPORT pliantTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
