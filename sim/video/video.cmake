# sim/video: asaa_sim_video, off-screen episode videos, clips and stills.
# MP4 and PNG are encoded by the ffmpeg program (frames piped to it), not by
# OpenCV's videoio/imgcodecs, which pull in ~240 shared libraries at start-up.
add_library(asaa_sim_video STATIC
  ${CMAKE_CURRENT_LIST_DIR}/clip_recorder.cpp
  ${CMAKE_CURRENT_LIST_DIR}/ffmpeg.cpp
  ${CMAKE_CURRENT_LIST_DIR}/frame_writer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/overlay.cpp
  ${CMAKE_CURRENT_LIST_DIR}/overlay_capture.cpp
  ${CMAKE_CURRENT_LIST_DIR}/video.cpp)
target_include_directories(asaa_sim_video PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_video)
target_link_libraries(asaa_sim_video
  PUBLIC asaa_sim_meters asaa_sim_sensors asaa_sim_io OpenCV::core
  PRIVATE OpenCV::imgproc Threads::Threads)
