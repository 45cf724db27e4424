# tests/core/map.cmake: local map and distance field tests
asaa_test(local_map_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/local_map_test.cpp LIBS asaa_core_map)
asaa_test(distance_field_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/distance_field_test.cpp LIBS asaa_core_map)
