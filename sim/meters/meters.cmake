# sim/meters: asaa_sim_meters, the metric definitions and the meters that take them
add_library(asaa_sim_meters STATIC
  ${CMAKE_CURRENT_LIST_DIR}/encounter_meter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/episode_meter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/invariant_meter.cpp
  ${CMAKE_CURRENT_LIST_DIR}/metrics.cpp
  ${CMAKE_CURRENT_LIST_DIR}/map_quality.cpp)
target_include_directories(asaa_sim_meters PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_sim_meters PUBLIC asaa_sim_loop asaa_sim_io)
asaa_target_defaults(asaa_sim_meters)
