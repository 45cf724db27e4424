# tools/experiment/experiment.cmake: asaa_experiment, the batch-experiment
# machinery behind `asaa run`, `sweep`, `merge`, `regress` and `slurm` (one run
# and its folder, the experiment plan, the process pool, the sweep, the merge,
# summaries, CSV, baselines, Slurm submission, the paired bootstrap and
# sign-flip statistics of report and bench). It includes nothing of
# tools/report, tools/bench or tools/cli.
add_library(asaa_experiment STATIC
  ${CMAKE_CURRENT_LIST_DIR}/experiment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/summary.cpp
  ${CMAKE_CURRENT_LIST_DIR}/process_pool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sweep.cpp
  ${CMAKE_CURRENT_LIST_DIR}/merge.cpp
  ${CMAKE_CURRENT_LIST_DIR}/regress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slurm.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slurm_submit.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run_output.cpp
  ${CMAKE_CURRENT_LIST_DIR}/run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stats.cpp)
target_include_directories(asaa_experiment PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_experiment PUBLIC asaa_scenarios asaa_config asaa_sim_io)
asaa_target_defaults(asaa_experiment)
