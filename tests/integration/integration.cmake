# tests/integration/integration.cmake: asaa_test(...) / asaa_bench(...) entries
