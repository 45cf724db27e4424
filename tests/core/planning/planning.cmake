# tests/core/planning: motion primitives and the path planner
asaa_test(motion_primitive_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/motion_primitive_test.cpp LIBS asaa_core_planning)
asaa_test(path_planner_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/path_planner_test.cpp LIBS asaa_core_planning)
