# tests/bench/bench.cmake: asaa_test(...) / asaa_bench(...) entries
asaa_bench(bench_map SOURCES ${CMAKE_CURRENT_LIST_DIR}/map_bench.cpp LIBS asaa_core_map)
asaa_bench(bench_sense SOURCES ${CMAKE_CURRENT_LIST_DIR}/sense_bench.cpp LIBS asaa_core_perception asaa_core_gaze)
asaa_bench(bench_render SOURCES ${CMAKE_CURRENT_LIST_DIR}/render_bench.cpp LIBS asaa_sim_sensors)
asaa_bench(bench_physics SOURCES ${CMAKE_CURRENT_LIST_DIR}/physics_bench.cpp LIBS asaa_sim_physics asaa_config)
asaa_bench(bench_avoid SOURCES ${CMAKE_CURRENT_LIST_DIR}/avoid_bench.cpp LIBS asaa_core_planning asaa_core_control asaa_core_map)
asaa_bench(bench_map_street SOURCES ${CMAKE_CURRENT_LIST_DIR}/map_street_bench.cpp LIBS asaa_core_map asaa_sim_sensors asaa_sim_physics asaa_config)
