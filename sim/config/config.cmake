# sim/config: asaa_config, the YAML archive behind every configuration file and --set
add_library(asaa_config STATIC ${CMAKE_CURRENT_LIST_DIR}/yaml_config.cpp)
target_include_directories(asaa_config PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_config PUBLIC asaa_core_base yaml-cpp)
asaa_target_defaults(asaa_config)
