# tests/sim/io: asaa_sim_io, the program's one way to start a child
# process, to read and atomically write a whole file, and to write and read JSON.
asaa_test(process_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/process_test.cpp LIBS asaa_sim_io)
target_include_directories(process_test PRIVATE ${PROJECT_SOURCE_DIR})
asaa_test(file_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/file_test.cpp LIBS asaa_sim_io)
target_include_directories(file_test PRIVATE ${PROJECT_SOURCE_DIR})
asaa_test(json_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/json_test.cpp LIBS asaa_sim_io)
