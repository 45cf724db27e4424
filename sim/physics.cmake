# sim/physics.cmake: sources of asaa_sim_physics, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_sim_physics INTERFACE)
target_link_libraries(asaa_sim_physics INTERFACE asaa_core_base)
