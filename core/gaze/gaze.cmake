# core/gaze: the sense update degree and the gaze planners.
asaa_core_library(asaa_core_gaze
  ${CMAKE_CURRENT_LIST_DIR}/sud.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gaze_planner.cpp)
target_link_libraries(asaa_core_gaze PUBLIC asaa_core_base)
