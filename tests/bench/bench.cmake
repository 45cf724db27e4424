# tests/bench/bench.cmake: asaa_test(...) / asaa_bench(...) entries
asaa_bench(bench_map SOURCES ${CMAKE_CURRENT_LIST_DIR}/map_bench.cpp LIBS asaa_core_map)
