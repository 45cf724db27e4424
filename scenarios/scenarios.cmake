# (placeholder until the first sources land)
add_library(asaa_scenarios INTERFACE)
target_link_libraries(asaa_scenarios INTERFACE asaa_sim)
