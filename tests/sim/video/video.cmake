# tests/sim/video.cmake: episode videos (overlays on scripted states, the real arena loop)
asaa_test(video_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/video_test.cpp
  LIBS asaa_sim_video asaa_scenarios)
