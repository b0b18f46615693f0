# cli.cmake — `pliant-validator replay`: bad input gives one error line and a non-zero exit; a
# planned trajectory replays to a result file.
set(_sim_data ${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/data)
set(_sim_work ${CMAKE_CURRENT_BINARY_DIR}/sim_cli_work)
file(MAKE_DIRECTORY ${_sim_work})
function(pliant_validator_error name regex)
  pliant_expect_error(validator_cli.${name} pliant-validator ${_sim_work} "${regex}" ${ARGN})
endfunction()

pliant_validator_error(missing_scenario "nope\\.yaml: file not found" ARGS replay ${_sim_data}/nope.yaml ${_sim_data}/nope.json)
pliant_validator_error(missing_trajectory "nope\\.json" ARGS replay ${_sim_data}/foam.yaml ${_sim_data}/nope.json)
pliant_validator_error(bad_setting "validation: speeed: unknown setting \\(known: world, time_step"
  ARGS replay ${_sim_data}/foam.yaml ${_sim_data}/nope.json --set speeed=1)
pliant_validator_error(listen_port_range "--listen: 127\\.0\\.0\\.1:99999: expected HOST:PORT with PORT in \\[0, 65535\\]"
  ARGS serve --listen 127.0.0.1:99999 --asset-root ${_sim_data})
pliant_validator_error(listen_garbage "--listen: garbage: expected HOST:PORT" ARGS serve --listen garbage --asset-root ${_sim_data})
pliant_validator_error(output_dir_missing "no/such/r\\.json: output directory does not exist"
  ARGS replay ${_sim_data}/free_space.yaml ${_sim_work}/free_traj.json -o ${_sim_work}/no/such/r.json -q)
set_tests_properties(validator_cli.output_dir_missing PROPERTIES DEPENDS validator_cli.plan_free_space)
pliant_validator_error(unknown_subcommand "pliant-validator: error: .*see pliant-validator --help" ARGS frobnicate)

# a trajectory planned in another scenario is refused, and the output file is left alone
add_test(NAME validator_cli.plan_free_space
  COMMAND pliant plan ${_sim_data}/free_space.yaml --planner direct -o ${_sim_work}/free_traj.json)
pliant_validator_error(other_scenario "scenario\\.sha256: trajectory was planned for another scenario \\('sim_free_space'"
  ARGS replay ${_sim_data}/foam.yaml ${_sim_work}/free_traj.json -o ${_sim_work}/keep.json KEEP ${_sim_work}/keep.json)
set_tests_properties(validator_cli.other_scenario PROPERTIES DEPENDS validator_cli.plan_free_space)

add_test(NAME validator_cli.replay_planned
  COMMAND ${CMAKE_COMMAND} -DPLIANT=$<TARGET_FILE:pliant> -DVALIDATOR=$<TARGET_FILE:pliant-validator>
          -DSCENARIO=${_sim_data}/foam.yaml -DWORK=${_sim_work}/replay_planned
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/replay_cli.cmake)

# Python reaches the service with python3-grpcio from the same proto.
add_test(NAME validator_python_client
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/python_client.py
          ${PROJECT_SOURCE_DIR}/sim_validator/proto/pliant_validator.proto $<TARGET_FILE:pliant-validator>
          $<TARGET_FILE:pliant> ${_sim_data}/foam.yaml ${_sim_work}/python)
set_tests_properties(validator_python_client PROPERTIES TIMEOUT 300)

# `pliant validate` without a server: one error line naming the server and the gRPC status
add_test(NAME validator_cli.validate_no_server
  COMMAND ${CMAKE_COMMAND} -DPLIANT=$<TARGET_FILE:pliant>
          "-DARGS=validate|${_sim_work}/free_traj.json|--server|127.0.0.1:1|--timeout|5"
          "-DREGEX=pliant: error: server 127\\.0\\.0\\.1:1: UNAVAILABLE" -DWORKDIR=${_sim_work}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/expect_error.cmake)
set_tests_properties(validator_cli.validate_no_server PROPERTIES DEPENDS validator_cli.plan_free_space)

# `pliant calibrate` refuses a trajectory planned in another scenario
pliant_expect_error(validator_cli.calibrate_other_scenario pliant ${_sim_work}
  "free_traj\\.json: scenario\\.sha256: trajectory was planned for another scenario \\('sim_free_space'"
  ARGS calibrate ${PROJECT_SOURCE_DIR}/configs/foam_press.yaml ${_sim_work}/free_traj.json -o ${_sim_work}/keep_c.yaml)
set_tests_properties(validator_cli.calibrate_other_scenario PROPERTIES DEPENDS validator_cli.plan_free_space)

# the settings table in docs/protocol.md is the one the validator prints
add_test(NAME validator_cli.settings_table_in_docs
  COMMAND ${CMAKE_COMMAND} -DVALIDATOR=$<TARGET_FILE:pliant-validator> -DDOC=${PROJECT_SOURCE_DIR}/docs/protocol.md
          -P ${CMAKE_CURRENT_SOURCE_DIR}/sim_validator/settings_doc.cmake)
