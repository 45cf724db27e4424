# tests/sim/meters: the map-quality meter
asaa_test(map_quality_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/map_quality_test.cpp LIBS asaa_sim_meters)
