# asaa_scenarios: scenario files, task logic (street, arena), episodes.
add_library(asaa_scenarios STATIC
  ${CMAKE_CURRENT_LIST_DIR}/episode.cpp)
target_include_directories(asaa_scenarios PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_scenarios PUBLIC asaa_sim asaa_config)
target_compile_definitions(asaa_scenarios PRIVATE ASAA_GIT_REVISION="${ASAA_GIT_REVISION}")
asaa_target_defaults(asaa_scenarios)
