# tools/sweep.cmake: asaa_tools, the batch-experiment machinery behind
# `asaa sweep`, `merge`, `report` and `regress` (the experiment plan, the
# process pool, the sweep, the merge, summaries, bootstrap statistics,
# baselines).
add_library(asaa_tools STATIC
  ${CMAKE_CURRENT_LIST_DIR}/experiment.cpp
  ${CMAKE_CURRENT_LIST_DIR}/csv.cpp
  ${CMAKE_CURRENT_LIST_DIR}/summary.cpp
  ${CMAKE_CURRENT_LIST_DIR}/process_pool.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sweep.cpp
  ${CMAKE_CURRENT_LIST_DIR}/merge.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stats.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report_html.cpp
  ${CMAKE_CURRENT_LIST_DIR}/claims.cpp
  ${CMAKE_CURRENT_LIST_DIR}/regress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/slurm.cpp)
target_include_directories(asaa_tools PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_tools PUBLIC asaa_scenarios asaa_config asaa_sim_io)
target_compile_definitions(asaa_tools PRIVATE ASAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
asaa_target_defaults(asaa_tools)
