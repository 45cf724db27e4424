# tests/sim/render: the OSMesa renderer (camera poses from the sensor suite)
asaa_test(renderer_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/renderer_test.cpp LIBS asaa_sim_sensors)
asaa_test(scene_meshes_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/scene_meshes_test.cpp LIBS asaa_sim_render_meshes)
