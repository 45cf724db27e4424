# tests/sim: the loop's own files at the top of sim/ (the schedule)
asaa_test(schedule_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/schedule_test.cpp LIBS asaa_sim_schedule)
