# client/ — pliant::validator_client, the C++ client of the pliant-validator service. Links gRPC but
# not Bullet, so the `pliant` CLI stays free of the simulator.
pliant_add_library(pliant_validator_client validator_client)
target_link_libraries(pliant_validator_client PRIVATE pliant::core pliant::validator_proto Threads::Threads)
