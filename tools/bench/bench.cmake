# tools/bench/bench.cmake: asaa_bench, `asaa bench` (per-module timings beside
# the paper's table, the closed loop's CPU split), its scaling study (the
# figure through bench_figure.py) and --against (two builds side by side).
# Of tools/ it uses tools/experiment only (the arrow bench -> experiment:
# OptionError, the process pool, the paired statistics).
add_library(asaa_bench STATIC
  ${CMAKE_CURRENT_LIST_DIR}/bench.cpp
  ${CMAKE_CURRENT_LIST_DIR}/scaling.cpp
  ${CMAKE_CURRENT_LIST_DIR}/against.cpp)
target_include_directories(asaa_bench PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_bench PUBLIC asaa_experiment asaa_scenarios asaa_sim_io)
target_compile_definitions(asaa_bench PRIVATE ASAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # finds bench_figure.py
asaa_target_defaults(asaa_bench)
