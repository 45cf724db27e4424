# core/sense.cmake: sources of asaa_core_sense, listed explicitly.
asaa_core_library(asaa_core_sense
  ${CMAKE_CURRENT_LIST_DIR}/sud.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gaze_planner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/time_sync.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detection_lifting.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hungarian.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tracker.cpp)
target_link_libraries(asaa_core_sense PUBLIC asaa_core_base)
