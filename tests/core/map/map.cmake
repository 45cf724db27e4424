# tests/core/map: the local map and its distance field
asaa_test(local_map_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/local_map_test.cpp LIBS asaa_core_map)
asaa_test(projective_free_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/projective_free_test.cpp LIBS asaa_core_map)
asaa_test(distance_field_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/distance_field_test.cpp LIBS asaa_core_map)
asaa_test(row_keys_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/row_keys_test.cpp LIBS asaa_core_map)
asaa_test(ray_walk_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/ray_walk_test.cpp LIBS asaa_core_map)
