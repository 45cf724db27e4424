# tests/core/gaze: SUD and the gaze planners
asaa_test(sud_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sud_test.cpp LIBS asaa_core_gaze)
asaa_test(gaze_planner_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/gaze_planner_test.cpp LIBS asaa_core_gaze)
