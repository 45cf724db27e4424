# sim/loop.cmake: asaa_sim_schedule, the one schedule of every periodic
# activity (sim/schedule.*), and asaa_sim_loop, the multi-rate closed loop (sim/loop.*).
add_library(asaa_sim_schedule STATIC ${CMAKE_CURRENT_LIST_DIR}/schedule.cpp)
target_include_directories(asaa_sim_schedule PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_sim_schedule PUBLIC asaa_core_base)
asaa_target_defaults(asaa_sim_schedule)

add_library(asaa_sim_loop STATIC ${CMAKE_CURRENT_LIST_DIR}/loop.cpp)
target_include_directories(asaa_sim_loop PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_sim_loop PUBLIC asaa_core asaa_sim_schedule asaa_sim_physics asaa_sim_sensors asaa_sim_io)
asaa_target_defaults(asaa_sim_loop)
