# core/sense.cmake: sources of asaa_core_sense, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_core_sense INTERFACE)
target_link_libraries(asaa_core_sense INTERFACE asaa_core_base)
