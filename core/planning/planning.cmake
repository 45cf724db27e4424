# core/planning: motion primitives and the sampling path planner.
asaa_core_library(asaa_core_planning
  ${CMAKE_CURRENT_LIST_DIR}/motion_primitive.cpp
  ${CMAKE_CURRENT_LIST_DIR}/path_planner.cpp)
target_link_libraries(asaa_core_planning PUBLIC asaa_core_base)
