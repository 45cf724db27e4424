# tests/core: the pipeline's wiring (streams in, gaze target and setpoint out)
asaa_test(pipeline_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/pipeline_test.cpp LIBS asaa_core_pipeline)
