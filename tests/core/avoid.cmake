# tests/core/avoid.cmake: asaa_test(...) / asaa_bench(...) entries
asaa_test(motion_primitive_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/motion_primitive_test.cpp LIBS asaa_core_avoid)
asaa_test(path_planner_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/path_planner_test.cpp LIBS asaa_core_avoid)
asaa_test(mixer_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/mixer_test.cpp LIBS asaa_core_avoid)
asaa_test(flight_controller_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/flight_controller_test.cpp LIBS asaa_core_avoid)
asaa_test(servo_controller_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/servo_controller_test.cpp LIBS asaa_core_avoid)
