# sim/config.cmake: sources of asaa_config, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_config INTERFACE)
target_link_libraries(asaa_config INTERFACE asaa_core_base)
