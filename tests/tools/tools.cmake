# tests/tools: experiment files, CSV, summaries, the process pool, sweeps
# (kill + resume, failures, shards), merges, bootstrap statistics, report and regress.
asaa_test(tools_stats_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/stats_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/stats.cpp)
target_include_directories(tools_stats_test PRIVATE ${PROJECT_SOURCE_DIR})
# one test program per unit of asaa_tools
asaa_test(tools_experiment_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_test.cpp LIBS asaa_tools)
asaa_test(tools_csv_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/csv_test.cpp LIBS asaa_tools)
asaa_test(tools_summary_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/summary_test.cpp LIBS asaa_tools)
asaa_test(tools_process_pool_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/process_pool_test.cpp LIBS asaa_tools)
asaa_test(tools_merge_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/merge_test.cpp LIBS asaa_tools)
asaa_test(tools_report_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp LIBS asaa_tools)
asaa_test(tools_regress_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/regress_test.cpp LIBS asaa_tools)
# the paper's claims and their verdict rule; the report page's encoders
asaa_test(tools_claims_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/claims_test.cpp LIBS asaa_tools)
# drives the built `asaa` binary (sweep, merge, report, regress as a user would)
# (it drives the binary, so it stays in the normal pass: the sanitizer build
# has neither it nor an ASan asaa)
asaa_test(tools_sweep_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_test.cpp LIBS asaa_tools TIMEOUT 600 UNSANITIZED)
if(TARGET tools_sweep_test)
  target_compile_definitions(tools_sweep_test PRIVATE ASAA_BINARY="$<TARGET_FILE:asaa>")
  add_dependencies(tools_sweep_test asaa)
endif()
# the CI regression sweep: collision counts per scenario x paradigm against the
# committed baseline (exit 1 and a table when they regress)
add_test(NAME ci_regress
  COMMAND asaa regress experiments/ci.yaml --jobs 2 --out ${PROJECT_BINARY_DIR}/regress-ci
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(ci_regress PROPERTIES TIMEOUT 900 LABELS regress)
# `config dump` of every shipped file loads back to identical structs
asaa_test(shipped_configs_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/shipped_configs_test.cpp LIBS asaa_tools)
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
# `asaa slurm`'s scripts, option checks and shard states (the cluster test is tests/slurm/)
asaa_test(tools_slurm_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/slurm_test.cpp LIBS asaa_tools)
# report.html (tools/report_html.hpp): a tiny sweep with collision clips and
# its report (the fixture, ~20 s), opened in headless Chromium from file://;
# made twice byte-identical but for its generated line; rendered without
# clips and with failed runs
add_test(NAME report_tiny_sweep
  COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${PROJECT_BINARY_DIR}/report-tiny' && '$<TARGET_FILE:asaa>' sweep tests/data/report/tiny.yaml --jobs 2 --out '${PROJECT_BINARY_DIR}/report-tiny' >/dev/null && '$<TARGET_FILE:asaa>' report '${PROJECT_BINARY_DIR}/report-tiny'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_tiny_sweep PROPERTIES FIXTURES_SETUP report_tiny TIMEOUT 300)
add_test(NAME report_browser_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/report_browser_test.py ${PROJECT_BINARY_DIR}/report-tiny
          --screenshot ${PROJECT_BINARY_DIR}/report-tiny/report_screenshot.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_browser_test PROPERTIES FIXTURES_REQUIRED report_tiny TIMEOUT 180)
add_test(NAME report_html_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/report_html_test.py $<TARGET_FILE:asaa>
          ${PROJECT_BINARY_DIR}/report-tiny ${PROJECT_BINARY_DIR}/report-html-test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_html_test PROPERTIES FIXTURES_REQUIRED report_tiny TIMEOUT 300)
