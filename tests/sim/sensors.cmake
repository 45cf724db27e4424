# tests/sim/sensors.cmake: asaa_test(...) / asaa_bench(...) entries
