# tools/ — the pliant-validator program: `replay` (one shot) and `serve` (the gRPC service, which runs
# each replay as a child `pliant-validator replay --progress-fd`).
add_executable(pliant-validator main.cpp replay_command.cpp serve.cpp)
target_compile_options(pliant-validator PRIVATE ${PLIANT_WARNINGS})
target_compile_definitions(pliant-validator PRIVATE PLIANT_VERSION="${PROJECT_VERSION}")
target_link_libraries(pliant-validator PRIVATE pliant::sim_validator pliant::validator_proto CLI11::CLI11
  nlohmann_json::nlohmann_json Threads::Threads)
install(TARGETS pliant-validator EXPORT pliantTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
