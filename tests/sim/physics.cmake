# tests/sim/physics.cmake: ODE quadrotor, Bullet collision world, pedestrians, worlds
asaa_test(quadrotor_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/quadrotor_test.cpp LIBS asaa_sim_physics)
