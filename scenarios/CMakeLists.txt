# asaa_scenarios: task logic (street, arena) over the simulated world.
include(${CMAKE_CURRENT_SOURCE_DIR}/scenarios.cmake)
