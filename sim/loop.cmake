# sim/loop.cmake: sources of asaa_sim_loop, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_sim_loop INTERFACE)
target_link_libraries(asaa_sim_loop INTERFACE asaa_core_base)
