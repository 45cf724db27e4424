# tests/core/avoid.cmake: asaa_test(...) / asaa_bench(...) entries
