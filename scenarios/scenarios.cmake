# asaa_scenarios: scenario files, task logic (street, arena), episodes.
add_library(asaa_scenarios STATIC
  ${CMAKE_CURRENT_LIST_DIR}/episode.cpp
  ${ASAA_REVISION_SOURCE})
add_dependencies(asaa_scenarios asaa_revision)
target_include_directories(asaa_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_scenarios PUBLIC asaa_sim asaa_config)
asaa_target_defaults(asaa_scenarios)
