# sim/physics: asaa_sim_physics, the ODE quadrotor, the Bullet collision world,
# the pedestrians and the world that steps them.
add_library(asaa_sim_physics STATIC
  ${CMAKE_CURRENT_LIST_DIR}/quadrotor.cpp
  ${CMAKE_CURRENT_LIST_DIR}/collision_world.cpp
  ${CMAKE_CURRENT_LIST_DIR}/pedestrians.cpp
  ${CMAKE_CURRENT_LIST_DIR}/world.cpp)
target_include_directories(asaa_sim_physics PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_sim_physics PUBLIC PkgConfig::ODE PkgConfig::BULLET asaa_core_base)
# ODE is built in double precision; make every user agree (ode/precision.h)
target_compile_definitions(asaa_sim_physics PUBLIC dIDEDOUBLE)
asaa_target_defaults(asaa_sim_physics)
