# cases.cmake — one ctest per bad input of `pliant` (brief: one clear error line, non-zero exit).
set(_bad ${PLIANT_TEST_DATA}/scenarios)
set(_work ${CMAKE_CURRENT_BINARY_DIR}/cli_work)
file(MAKE_DIRECTORY ${_work})
function(pliant_cli_error name regex)
  pliant_expect_error(cli.${name} pliant ${_work} "${regex}" ${ARGN})
endfunction()

pliant_cli_error(missing_file "nope\\.yaml: file not found" ARGS inspect ${_bad}/nope.yaml)
pliant_cli_error(directory "is a directory" ARGS inspect ${_bad})
pliant_cli_error(empty_file "empty\\.yaml.*the file is empty" ARGS inspect ${_bad}/empty.yaml)
pliant_cli_error(malformed_yaml "malformed_yaml\\.yaml:5:[0-9]+: malformed YAML" ARGS inspect ${_bad}/malformed_yaml.yaml)
pliant_cli_error(unknown_key "unknown_key\\.yaml:7: grid\\.resolutoin: unknown key" ARGS inspect ${_bad}/unknown_key.yaml)
pliant_cli_error(duplicate_key "duplicate_key\\.yaml:4: grid\\.resolution: duplicate key" ARGS inspect ${_bad}/duplicate_key.yaml)
pliant_cli_error(negative_seed "--seed: Value -1 not in range 0 to" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --seed -1)
pliant_cli_error(huge_seed "--seed" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --seed 99999999999999999999999)
pliant_cli_error(output_is_directory "is a directory" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml -o ${_work})
pliant_cli_error(sweep_no_solution "sweep: no value of p found a path" ARGS sweep ${PROJECT_SOURCE_DIR}/configs/multi_cost.yaml --variant hard_robot_hard_env --p 0,0.5,1 -q)
pliant_cli_error(unknown_nested_key "environment\\[0\\]\\.colour: unknown key" ARGS inspect ${_bad}/unknown_nested_key.yaml)
pliant_cli_error(nan_value "grid\\.resolution: NaN is not allowed" ARGS inspect ${_bad}/nan_value.yaml)
pliant_cli_error(negative_value "environment\\[0\\]\\.size\\[1\\]: out of range .* got -0\\.1" ARGS inspect ${_bad}/negative_value.yaml)
pliant_cli_error(deformability_range "deformability: out of range \\[0, 1\\], got 1\\.5" ARGS inspect ${_bad}/deformability_range.yaml)
pliant_cli_error(nan_sensitivity "sensitivity: NaN is not allowed; write 'forbidden'" ARGS inspect ${_bad}/nan_sensitivity.yaml)
pliant_cli_error(bad_quaternion "start\\.quaternion: quaternion must be unit length" ARGS inspect ${_bad}/bad_quaternion.yaml)
pliant_cli_error(unknown_material "unknown material 'jelly'" ARGS inspect ${_bad}/unknown_material.yaml)
pliant_cli_error(missing_key "robot\\.material: required key is missing" ARGS inspect ${_bad}/missing_key.yaml)
pliant_cli_error(start_outside "start\\.position: \\[0\\.5, 0\\.04, 0\\.12\\] is outside the grid" ARGS inspect ${_bad}/start_outside.yaml)
pliant_cli_error(robot_sticks_out "goal\\.position: robot at .* sticks out of the grid" ARGS inspect ${_bad}/robot_sticks_out.yaml)
pliant_cli_error(goal_infeasible "goal: robot at .* is infeasible" ARGS inspect ${_bad}/goal_infeasible.yaml)
pliant_cli_error(grid_too_large "grid: grid of 2000x2000x2000 .* more than max_memory_mb" ARGS inspect ${_bad}/grid_too_large.yaml)
pliant_cli_error(mesh_missing "mesh file not found" ARGS inspect ${_bad}/mesh_missing.yaml)
pliant_cli_error(mesh_unknown_format "mesh\\.xyz.*xyz" ARGS inspect ${_bad}/mesh_unknown_format.yaml)
pliant_cli_error(mesh_no_faces "garbage\\.obj.*no faces" ARGS inspect ${_bad}/mesh_no_faces.yaml)
pliant_cli_error(mesh_empty_file "empty\\.stl" ARGS inspect ${_bad}/mesh_empty_file.yaml)
pliant_cli_error(shape_key_mismatch "environment\\[0\\]\\.radius: not used by shape 'box'" ARGS inspect ${_bad}/shape_key_mismatch.yaml)
pliant_cli_error(bad_slice "--slice: w=3: expected AXIS=VALUE" ARGS inspect ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --slice w=3)
pliant_cli_error(slice_outside "--slice: z: 5\\.0+ is outside the grid" ARGS inspect ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --slice z=5 --no-sdf)
pliant_cli_error(unknown_planner "planner: nope: unknown planner \\(known: .*direct" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --planner nope)
pliant_cli_error(unknown_param "direct: stepp: unknown parameter \\(known: step, max_waypoints\\)"
  ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --planner direct --set stepp=1 -o ${_work}/keep.json KEEP ${_work}/keep.json)
pliant_cli_error(param_range "direct: step: out of range" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --planner direct --set step=-1)
pliant_cli_error(param_nan "direct: step: must be finite" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --planner direct --set step=nan)
pliant_cli_error(astar_p_range "astar: p: out of range \\[0, 1\\], got 1.5" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --set p=1.5)
pliant_cli_error(astar_connectivity "astar: connectivity: out of range" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --set connectivity=27)
pliant_cli_error(unknown_variant "variants: unknown variant 'squishy' \\(known: hard_robot_soft_env"
  ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --variant squishy)
pliant_cli_error(sweep_bad_range "--p: 0:2:0.1: p must be in \\[0, 1\\], got 2" ARGS sweep ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --p 0:2:0.1)
pliant_cli_error(sweep_sets_p "--set: p: p is swept; use --p" ARGS sweep ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --set p=0.3)
pliant_cli_error(no_path "pliant: error: astar: no_path: no feasible lattice path from start to goal" ARGS plan ${PROJECT_SOURCE_DIR}/configs/multi_cost.yaml --variant hard_robot_hard_env)
pliant_cli_error(bad_set_syntax "--set: step: expected key=value" ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml --set step)
pliant_cli_error(unknown_subcommand "pliant: error: .*(see pliant --help)" ARGS frobnicate)
pliant_cli_error(output_dir_missing "no/such/dir/t\\.json: output directory does not exist"
  ARGS plan ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml -o ${_work}/no/such/dir/t.json)

# Good paths: these must succeed.
add_test(NAME cli.inspect_default COMMAND pliant inspect ${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml
         --slice z=0.12 --slice-out ${_work}/slice.png --json ${_work}/inspect.json)
set_tests_properties(cli.inspect_default PROPERTIES PASS_REGULAR_EXPRESSION "grid +30 x 60 x 30 = 54000 voxels")
add_test(NAME cli.sweep_outputs COMMAND ${CMAKE_COMMAND} -DPLIANT=$<TARGET_FILE:pliant> -DWORK=${_work}
  -DSCENARIO=${PROJECT_SOURCE_DIR}/configs/triple_wall.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep_outputs.cmake)
add_test(NAME cli.bench_sampling_outputs COMMAND ${CMAKE_COMMAND} -DPLIANT=$<TARGET_FILE:pliant> -DWORK=${_work}
  -DSCENARIO=${PROJECT_SOURCE_DIR}/configs/wall_6dof.yaml -P ${CMAKE_CURRENT_SOURCE_DIR}/cli/bench_sampling.cmake)
pliant_cli_error(bench_only_unknown "--only: rrt_star: no planner selected"
  ARGS bench sampling ${PROJECT_SOURCE_DIR}/configs/wall_6dof.yaml --only rrt_star)
pliant_cli_error(bench_runs_zero "--runs: 0: must be at least 1" ARGS bench sampling ${PROJECT_SOURCE_DIR}/configs/wall_6dof.yaml --runs 0)
pliant_cli_error(trrt_bad_param "trrt: gradient_step: unknown parameter"
  ARGS plan ${PROJECT_SOURCE_DIR}/configs/wall_6dof.yaml --planner trrt --set gradient_step=0.1)
add_test(NAME cli.planners COMMAND pliant planners)
set_tests_properties(cli.planners PROPERTIES PASS_REGULAR_EXPRESSION "direct .*\n +step +double")

# `pliant pipeline`: bad output directory, unknown variant or planner, no planner result, bad option values
set(_pipe_scene ${PLIANT_TEST_DATA}/scenarios/pipeline_small.yaml)
pliant_cli_error(pipeline_output_is_file "-o: .*keep_pipeline\\.txt: exists and is not a directory"
  ARGS pipeline ${_pipe_scene} -o ${_work}/keep_pipeline.txt -q KEEP ${_work}/keep_pipeline.txt)
pliant_cli_error(pipeline_unknown_variant "unknown variant 'squishy'"
  ARGS pipeline ${_pipe_scene} -o ${_work}/pipeline_variant --variants foam,squishy -q)
pliant_cli_error(pipeline_unknown_planner "planner: nope: unknown planner"
  ARGS pipeline ${_pipe_scene} -o ${_work}/pipeline_planner --planners trrt,nope -q)
pliant_cli_error(pipeline_no_path "no planner found a path \\(astar at p=0: no_path"
  ARGS pipeline ${PROJECT_SOURCE_DIR}/configs/multi_cost.yaml --variants hard_robot_hard_env --p 0,0.5,1
       -o ${_work}/pipeline_no_path -q)
pliant_cli_error(pipeline_bad_holdout "--holdout: 1\\.0+: must be in \\[0, 1\\)"
  ARGS pipeline ${_pipe_scene} -o ${_work}/pipeline_holdout --holdout 1 -q)
pliant_cli_error(pipeline_bad_setting "validation: .*no trajectory could be validated \\(INVALID_ARGUMENT: .*speeed: unknown setting"
  ARGS pipeline ${_pipe_scene} -o ${_work}/pipeline_setting --p 0 --set speeed=1 -q)

# calibration (pliant calibrate, pliant plan --calibration): bad input is one error line
set(_calib ${PLIANT_TEST_DATA}/calibration)
set(_press ${PROJECT_SOURCE_DIR}/configs/foam_press.yaml)
pliant_cli_error(plan_calibration_other_scenario
  "settings_mismatch\\.yaml:[0-9]+: scenario\\.sha256: calibration is for scenario 'calib_tiny' with hash [0-9a-f]+, but .*foam_press\\.yaml has hash"
  ARGS plan ${_press} --calibration ${_calib}/settings_mismatch.yaml -o ${_work}/keep.json KEEP ${_work}/keep.json)
pliant_cli_error(plan_calibration_settings
  "settings_mismatch\\.yaml:[0-9]+: validator_settings\\.[a-z_]+: calibrated with [^,]+, the scenario's validator uses"
  ARGS plan ${_bad}/calib_tiny.yaml -o ${_work}/keep.json KEEP ${_work}/keep.json)
pliant_cli_error(plan_calibration_variant "scenario\\.variant: calibration is for variant ''"
  ARGS plan ${_bad}/calib_tiny.yaml --variant soft)
pliant_cli_error(calibration_unknown_key "unknown_key\\.yaml:38: fits\\.ratio_mean\\.bogus: unknown key"
  ARGS plan ${_press} --calibration ${_calib}/unknown_key.yaml)
pliant_cli_error(calibration_missing "nope\\.yaml: file not found" ARGS plan ${_press} --calibration ${_calib}/nope.yaml)
pliant_cli_error(calibrate_holdout_range "--holdout: 1\\.0+: must be in \\[0, 1\\)"
  ARGS calibrate ${_press} --holdout 1 -o ${_work}/keep.yaml KEEP ${_work}/keep.yaml)
pliant_cli_error(calibrate_bad_method "--method: median: unknown calibration method 'median'"
  ARGS calibrate ${_press} --method median -o ${_work}/keep.yaml)
pliant_cli_error(calibrate_unknown_setting "validation: speeed: unknown setting"
  ARGS calibrate ${_press} --set speeed=1 -o ${_work}/keep.yaml)
pliant_cli_error(calibrate_runs_zero "--runs: 0: must be at least 1" ARGS calibrate ${_press} --runs 0 -o ${_work}/keep.yaml)
pliant_cli_error(calibrate_output_dir "-o: .*no/dir/c\\.yaml: output directory does not exist"
  ARGS calibrate ${_press} -o ${_work}/no/dir/c.yaml)
pliant_cli_error(calibrate_trajectory_missing "nope\\.json: file not found" ARGS calibrate ${_press} ${_work}/nope.json -o ${_work}/keep.yaml)
# every replay diverges (a divergence guard far below the towing speed): excluded, and with nothing left one error line
pliant_cli_error(calibrate_all_diverged
  "samples: no usable sample \\(1 given, 1 failed or diverged; direct-seed0001: diverged: .*divergence_speed 0\\.001"
  ARGS calibrate ${_press} --planner direct --runs 1 --set divergence_speed=0.001 -q -o ${_work}/keep.yaml KEEP ${_work}/keep.yaml)
# no server answers: every validation failed
pliant_cli_error(calibrate_no_server "samples: no usable sample \\(1 given, 1 failed or diverged; direct-seed0001: failed: .*UNAVAILABLE"
  ARGS calibrate ${_press} --planner direct --runs 1 --server 127.0.0.1:1 -q -o ${_work}/keep.yaml KEEP ${_work}/keep.yaml)
