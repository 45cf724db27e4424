# tests/core/perception: time sync, detection lifting, Hungarian, tracker
asaa_test(time_sync_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/time_sync_test.cpp LIBS asaa_core_perception)
asaa_test(detection_lifting_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/detection_lifting_test.cpp LIBS asaa_core_perception)
asaa_test(hungarian_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/hungarian_test.cpp LIBS asaa_core_perception)
asaa_test(tracker_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/tracker_test.cpp LIBS asaa_core_perception)
