# core/pipeline.cmake: the robot stack wired together.
asaa_core_library(asaa_core_pipeline pipeline.cpp)
target_link_libraries(asaa_core_pipeline PUBLIC asaa_core_sense asaa_core_map asaa_core_avoid asaa_core_base)
