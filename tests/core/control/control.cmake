# tests/core/control: mixer, flight controller, servo
asaa_test(mixer_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/mixer_test.cpp LIBS asaa_core_control)
asaa_test(flight_controller_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/flight_controller_test.cpp LIBS asaa_core_control)
asaa_test(servo_controller_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/servo_controller_test.cpp LIBS asaa_core_control)
