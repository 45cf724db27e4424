# tests/core/sense.cmake: unit tests of SUD, gaze planners, time sync, lifting, Hungarian, tracker
asaa_test(sud_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sud_test.cpp LIBS asaa_core_sense)
asaa_test(gaze_planner_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/gaze_planner_test.cpp LIBS asaa_core_sense)
asaa_test(time_sync_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/time_sync_test.cpp LIBS asaa_core_sense)
asaa_test(detection_lifting_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/detection_lifting_test.cpp LIBS asaa_core_sense)
asaa_test(hungarian_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/hungarian_test.cpp LIBS asaa_core_sense)
asaa_test(tracker_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/tracker_test.cpp LIBS asaa_core_sense)
