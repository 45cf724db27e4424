# sim/sensors: asaa_sim_sensors, the depth/stereo/detector/pose/encoder models
# and the sensor suite that renders through sim/render.
add_library(asaa_sim_sensors STATIC
  ${CMAKE_CURRENT_LIST_DIR}/depth_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stereo_matcher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detector_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sensors.cpp)
target_include_directories(asaa_sim_sensors PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_sensors)
target_link_libraries(asaa_sim_sensors
  PUBLIC asaa_core_base asaa_sim_render asaa_sim_schedule
  PRIVATE OpenCV::calib3d OpenCV::imgproc OpenCV::core)
