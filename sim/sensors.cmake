# sim/sensors.cmake: sources of asaa_sim_sensors, listed explicitly.
add_library(asaa_sim_sensors STATIC
  ${CMAKE_CURRENT_LIST_DIR}/renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/depth_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/stereo_matcher.cpp
  ${CMAKE_CURRENT_LIST_DIR}/detector_model.cpp
  ${CMAKE_CURRENT_LIST_DIR}/sensors.cpp)
target_include_directories(asaa_sim_sensors PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_sensors)
# libOSMesa carries its own GL dispatch: never link libGL beside it
target_link_libraries(asaa_sim_sensors
  PUBLIC asaa_core_base
  PRIVATE PkgConfig::OSMESA OpenCV::calib3d OpenCV::imgproc OpenCV::core)
