# core/avoid.cmake: sources of asaa_core_avoid, listed explicitly.
asaa_core_library(asaa_core_avoid
  motion_primitive.cpp
  path_planner.cpp
  mixer.cpp
  flight_controller.cpp
  servo_controller.cpp)
target_link_libraries(asaa_core_avoid PUBLIC asaa_core_base)
