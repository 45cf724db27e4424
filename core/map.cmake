# core/map.cmake: the egocentric local map and its distance field.
asaa_core_library(asaa_core_map local_map.cpp distance_field.cpp)
target_link_libraries(asaa_core_map PUBLIC asaa_core_base)
