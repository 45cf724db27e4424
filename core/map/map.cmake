# core/map: the egocentric local map and its distance field.
asaa_core_library(asaa_core_map
  ${CMAKE_CURRENT_LIST_DIR}/backprojection.cpp
  ${CMAKE_CURRENT_LIST_DIR}/distance_field.cpp
  ${CMAKE_CURRENT_LIST_DIR}/end_voxels.cpp
  ${CMAKE_CURRENT_LIST_DIR}/local_map.cpp
  ${CMAKE_CURRENT_LIST_DIR}/projective_free.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ray_walk.cpp
  ${CMAKE_CURRENT_LIST_DIR}/row_keys.cpp)
target_link_libraries(asaa_core_map PUBLIC asaa_core_base)
