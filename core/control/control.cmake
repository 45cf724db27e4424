# core/control: the mixer, the flight controller and the head servo.
asaa_core_library(asaa_core_control
  ${CMAKE_CURRENT_LIST_DIR}/mixer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/flight_controller.cpp
  ${CMAKE_CURRENT_LIST_DIR}/servo_controller.cpp)
target_link_libraries(asaa_core_control PUBLIC asaa_core_base)
