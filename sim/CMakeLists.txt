# sim/: the world. Truth lives here; core/ never links against it.
# One library per folder; the closed loop (loop.*) sits at the top.

include(${CMAKE_CURRENT_SOURCE_DIR}/io/io.cmake)            # asaa_sim_io: child processes, atomic files, JSON; std only
include(${CMAKE_CURRENT_SOURCE_DIR}/config/config.cmake)    # asaa_config: the YAML archive, world schema
include(${CMAKE_CURRENT_SOURCE_DIR}/physics/physics.cmake)  # asaa_sim_physics: ODE quadrotor, Bullet, pedestrians
include(${CMAKE_CURRENT_SOURCE_DIR}/render/render.cmake)    # asaa_sim_render: OSMesa renderer
include(${CMAKE_CURRENT_SOURCE_DIR}/sensors/sensors.cmake)  # asaa_sim_sensors: depth, stereo, detector, pose, encoder
include(${CMAKE_CURRENT_SOURCE_DIR}/loop.cmake)             # asaa_sim_loop: the multi-rate closed loop
include(${CMAKE_CURRENT_SOURCE_DIR}/meters/meters.cmake)    # asaa_sim_meters: metrics, encounter and map-quality meters
include(${CMAKE_CURRENT_SOURCE_DIR}/video/video.cmake)      # asaa_sim_video: episode videos and stills

add_library(asaa_sim INTERFACE)
target_link_libraries(asaa_sim INTERFACE asaa_sim_video asaa_sim_meters asaa_sim_loop asaa_sim_sensors
                      asaa_sim_render asaa_sim_physics asaa_config asaa_sim_io)
