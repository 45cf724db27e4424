# sim/: the world. Truth lives here; core/ never links against it.

# asaa_sim_io: child processes, whole files (atomic writes) and JSON; std only
include(${CMAKE_CURRENT_SOURCE_DIR}/io.cmake)
# asaa_config: the YAML archive behind every configuration file and --set
include(${CMAKE_CURRENT_SOURCE_DIR}/config.cmake)
# asaa_sim_physics: ODE quadrotor, Bullet collision world, pedestrians, worlds
include(${CMAKE_CURRENT_SOURCE_DIR}/physics.cmake)
# asaa_sim_sensors: OSMesa renderer, depth/stereo/detector/pose/encoder models
include(${CMAKE_CURRENT_SOURCE_DIR}/sensors.cmake)
# asaa_sim_loop: the multi-rate closed loop, metrics, video
include(${CMAKE_CURRENT_SOURCE_DIR}/loop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/video.cmake)  # asaa_sim_video: episode videos and stills

add_library(asaa_sim INTERFACE)
target_link_libraries(asaa_sim INTERFACE asaa_sim_video asaa_sim_loop asaa_sim_sensors asaa_sim_physics asaa_config asaa_sim_io)
