# tests/sim/sensors: depth, stereo, detector models and the sensor suite
asaa_test(depth_model_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/depth_model_test.cpp LIBS asaa_sim_sensors)
asaa_test(detector_model_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/detector_model_test.cpp LIBS asaa_sim_sensors)
asaa_test(stereo_matcher_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/stereo_matcher_test.cpp LIBS asaa_sim_sensors)
asaa_test(sensors_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/sensors_test.cpp LIBS asaa_sim_sensors)
