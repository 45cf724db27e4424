# tests/sim/config.cmake: asaa_test(...) / asaa_bench(...) entries
