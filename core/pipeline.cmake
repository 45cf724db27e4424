# core/pipeline.cmake: the robot stack wired together.
asaa_core_library(asaa_core_pipeline pipeline.cpp)
target_link_libraries(asaa_core_pipeline PUBLIC asaa_core_perception asaa_core_gaze asaa_core_map asaa_core_planning asaa_core_control asaa_core_base)
