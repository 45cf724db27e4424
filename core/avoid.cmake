# core/avoid.cmake: sources of asaa_core_avoid, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_core_avoid INTERFACE)
target_link_libraries(asaa_core_avoid INTERFACE asaa_core_base)
