# core/gaze: the sense update degree, the gaze planners and the actuators that realise their targets.
asaa_core_library(asaa_core_gaze
  ${CMAKE_CURRENT_LIST_DIR}/sud.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gaze_planner.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gaze_actuator.cpp
  ${CMAKE_CURRENT_LIST_DIR}/gaze_policy.cpp)
target_link_libraries(asaa_core_gaze PUBLIC asaa_core_control asaa_core_base)
