# core/pipeline.cmake: sources of asaa_core_pipeline, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_core_pipeline INTERFACE)
target_link_libraries(asaa_core_pipeline INTERFACE asaa_core_base)
