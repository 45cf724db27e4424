# tests/sim/physics: ODE quadrotor, Bullet collision world, pedestrians, worlds
asaa_test(quadrotor_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/quadrotor_test.cpp LIBS asaa_sim_physics)
asaa_test(collision_world_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/collision_world_test.cpp LIBS asaa_sim_physics)
asaa_test(pedestrians_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/pedestrians_test.cpp LIBS asaa_sim_physics asaa_config)
asaa_test(world_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/world_test.cpp LIBS asaa_sim_physics asaa_config)
