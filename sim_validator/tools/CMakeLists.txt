# tools/ — the pliant-validator program (replay one shot; serve the gRPC service).
add_executable(pliant-validator main.cpp replay_command.cpp)
target_compile_options(pliant-validator PRIVATE ${PLIANT_WARNINGS})
target_link_libraries(pliant-validator PRIVATE pliant::sim_validator CLI11::CLI11)
install(TARGETS pliant-validator EXPORT pliantTargets RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
