# core/perception: time sync, detection lifting, Hungarian assignment, tracker.
asaa_core_library(asaa_core_perception
  ${CMAKE_CURRENT_LIST_DIR}/time_sync.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detection_lifting.cpp
  ${CMAKE_CURRENT_LIST_DIR}/hungarian.cpp
  ${CMAKE_CURRENT_LIST_DIR}/tracker.cpp)
target_link_libraries(asaa_core_perception PUBLIC asaa_core_base)
