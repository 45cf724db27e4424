# tests/core/sense.cmake: asaa_test(...) / asaa_bench(...) entries
