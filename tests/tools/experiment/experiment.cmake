# tests/tools/experiment: experiment files, CSV, summaries, the process pool,
# sweeps (kill + resume, failures, shards), merges, regress and Slurm scripts.
# one test program per unit of asaa_experiment
asaa_test(tools_experiment_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/experiment_test.cpp LIBS asaa_experiment)
asaa_test(tools_csv_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/csv_test.cpp LIBS asaa_experiment)
asaa_test(tools_summary_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/summary_test.cpp LIBS asaa_experiment)
asaa_test(tools_process_pool_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/process_pool_test.cpp LIBS asaa_experiment)
asaa_test(tools_merge_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/merge_test.cpp LIBS asaa_experiment)
asaa_test(tools_regress_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/regress_test.cpp LIBS asaa_experiment)
# drives the built `asaa` binary (sweep, merge, report, regress as a user would)
# (it drives the binary, so it stays in the normal pass: the sanitizer build
# has neither it nor an ASan asaa)
asaa_test(tools_sweep_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sweep_test.cpp LIBS asaa_experiment TIMEOUT 600 UNSANITIZED)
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
asaa_test(shipped_configs_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/shipped_configs_test.cpp LIBS asaa_experiment)
# `asaa slurm`'s scripts, option checks and shard states (the cluster test is tests/slurm/)
asaa_test(tools_slurm_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/slurm_test.cpp LIBS asaa_experiment)
# SubmitSlurm: its checks, a dry run, submissions through an sbatch stand-in
asaa_test(tools_slurm_submit_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/slurm_submit_test.cpp LIBS asaa_experiment)
# the paired bootstrap and sign-flip statistics (of report and bench)
asaa_test(tools_stats_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/stats_test.cpp
  ${PROJECT_SOURCE_DIR}/tools/experiment/stats.cpp)
target_include_directories(tools_stats_test PRIVATE ${PROJECT_SOURCE_DIR})
