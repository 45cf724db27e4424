# sim/render: asaa_sim_render, the off-screen OSMesa renderer (depth, ids, colour)
add_library(asaa_sim_render STATIC ${CMAKE_CURRENT_LIST_DIR}/renderer.cpp)
target_include_directories(asaa_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_render)
# libOSMesa carries its own GL dispatch: never link libGL beside it
target_link_libraries(asaa_sim_render PUBLIC asaa_core_base PRIVATE PkgConfig::OSMESA)
