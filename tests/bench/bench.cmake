# tests/bench/bench.cmake: asaa_test(...) / asaa_bench(...) entries
