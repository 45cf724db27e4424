# sim/video.cmake: asaa_sim_video, off-screen episode videos and stills.
# imgcodecs (PNG stills) is not among the top-level OpenCV components
find_package(AsaaOpenCV REQUIRED COMPONENTS imgcodecs)
add_library(asaa_sim_video STATIC
  ${CMAKE_CURRENT_LIST_DIR}/video.cpp)
target_include_directories(asaa_sim_video PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_video)
target_link_libraries(asaa_sim_video
  PUBLIC asaa_sim_loop asaa_sim_sensors OpenCV::core
  PRIVATE OpenCV::imgproc OpenCV::videoio OpenCV::imgcodecs Threads::Threads)
