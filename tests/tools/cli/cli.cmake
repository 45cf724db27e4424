# tests/tools/cli: the `asaa` command line's option checks, as a user meets them.
# seeds outside [0, 2^31 - 1] are refused before anything runs, never wrapped
foreach(seed -1 18446744073709551616 2147483648 1e3)
  add_test(NAME cli_run_seed_${seed}
    COMMAND $<TARGET_FILE:asaa> run scenarios/street.yaml --seed ${seed} --duration 0.01 --quiet
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(cli_run_seed_${seed} PROPERTIES PASS_REGULAR_EXPRESSION
    "--seed: expected an integer in \\[0, 2147483647\\], got \"${seed}\"")
endforeach()
# output places are proven writable before the episode: a trace inside a new
# --out folder works, an --out under a file is refused at once
add_test(NAME cli_run_trace_in_new_out
  COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${PROJECT_BINARY_DIR}/cli_run_new' && '$<TARGET_FILE:asaa>' run scenarios/street.yaml --duration 0.1 --quiet --out '${PROJECT_BINARY_DIR}/cli_run_new' --trace '${PROJECT_BINARY_DIR}/cli_run_new/trace.csv' && test -s '${PROJECT_BINARY_DIR}/cli_run_new/trace.csv' && test -s '${PROJECT_BINARY_DIR}/cli_run_new/metrics.json'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
add_test(NAME cli_run_out_under_a_file
  COMMAND $<TARGET_FILE:asaa> run scenarios/street.yaml --duration 0.1 --quiet --out ${PROJECT_BINARY_DIR}/CMakeCache.txt/sub
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_out_under_a_file PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --out: cannot create the folder [^\n]*CMakeCache\\.txt/sub \\(Not a directory\\)")
# the version is the checkout's revision at build time (cmake/AsaaRevision.cmake)
add_test(NAME cli_version_is_the_built_revision
  COMMAND ${CMAKE_COMMAND} -DASAA=$<TARGET_FILE:asaa> -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
          -P ${CMAKE_CURRENT_LIST_DIR}/revision_check.cmake)
add_test(NAME cli_run_duration_nan
  COMMAND $<TARGET_FILE:asaa> run scenarios/street.yaml --duration nan --quiet
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_duration_nan PROPERTIES PASS_REGULAR_EXPRESSION
  "--duration: expected a finite number >= 0, got \"nan\"")
# config check refuses what cannot work at the key, with the reason (the rest of
# the rules: tests/scenarios/scenario_config_test.cpp, through the same loader)
add_test(NAME cli_config_check_start_in_a_wall
  COMMAND $<TARGET_FILE:asaa> config check scenarios/street.yaml --set "task.start_W=[0, 3.9, 1.5]"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_config_check_start_in_a_wall PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --set task.start_W=\\[0, 3.9, 1.5\\]: task.start_W: \\[0, 3.9, 1.5\\] is touching \"shop_north_0\"")
add_test(NAME cli_config_check_bounded_planner_work
  COMMAND $<TARGET_FILE:asaa> config check scenarios/street.yaml --set planner.check_dt_s=1e-9
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_config_check_bounded_planner_work PROPERTIES PASS_REGULAR_EXPRESSION
  "error: --set planner.check_dt_s=1e-9: planner.check_dt_s: expected at most 2000 samples per candidate")
# --strict: a run with a warning (here no track: confirm_hits out of reach) fails with exit 1 and says why;
# without --strict the same run exits 0 and keeps the warning in metrics.json
add_test(NAME cli_run_strict_fails_a_warned_run
  COMMAND ${CMAKE_COMMAND} -E env sh -c "'$<TARGET_FILE:asaa>' run scenarios/street.yaml --duration 4 --quiet --set detector.min_visible_px=70000 --strict --out '${PROJECT_BINARY_DIR}/cli_strict'; test $? -eq 1 && grep -q '\"status\": \"failed\"' '${PROJECT_BINARY_DIR}/cli_strict/metrics.json' && '$<TARGET_FILE:asaa>' run scenarios/street.yaml --duration 4 --quiet --set detector.min_visible_px=70000 --out '${PROJECT_BINARY_DIR}/cli_strict' 2>&1 && grep -q 'no track was ever confirmed' '${PROJECT_BINARY_DIR}/cli_strict/metrics.json' && echo strict-checks-held"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(cli_run_strict_fails_a_warned_run PROPERTIES PASS_REGULAR_EXPRESSION
  "run: --strict: 1 warning, the first: tracker: no track was ever confirmed.*strict-checks-held")
