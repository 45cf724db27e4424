# tests/sim/physics.cmake: asaa_test(...) / asaa_bench(...) entries
