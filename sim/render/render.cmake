# sim/render: asaa_sim_render_meshes, the renderer's CPU meshes (no GL), and
# asaa_sim_render, the off-screen OSMesa renderer (depth, ids, colour)
add_library(asaa_sim_render_meshes STATIC ${CMAKE_CURRENT_LIST_DIR}/scene_meshes.cpp)
target_include_directories(asaa_sim_render_meshes PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_render_meshes)
target_link_libraries(asaa_sim_render_meshes PUBLIC asaa_core_base)

add_library(asaa_sim_render STATIC
  ${CMAKE_CURRENT_LIST_DIR}/gl_functions.cpp
  ${CMAKE_CURRENT_LIST_DIR}/renderer.cpp
  ${CMAKE_CURRENT_LIST_DIR}/shaders.cpp)
target_include_directories(asaa_sim_render PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_render)
# libOSMesa carries its own GL dispatch: never link libGL beside it
target_link_libraries(asaa_sim_render PUBLIC asaa_core_base PRIVATE asaa_sim_render_meshes PkgConfig::OSMESA)
