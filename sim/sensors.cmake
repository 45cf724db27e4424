# sim/sensors.cmake: sources of asaa_sim_sensors, listed explicitly.
# (placeholder until the first sources land)
add_library(asaa_sim_sensors INTERFACE)
target_link_libraries(asaa_sim_sensors INTERFACE asaa_core_base)
