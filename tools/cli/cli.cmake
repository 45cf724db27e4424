# tools/cli/cli.cmake: the `asaa` executable (build/asaa). main.cpp holds the
# command table; one source file per command (cmd_<name>.cpp, declared in
# commands.hpp) parses its options and calls its library.
add_executable(asaa
  ${CMAKE_CURRENT_LIST_DIR}/main.cpp
  ${CMAKE_CURRENT_LIST_DIR}/config_kinds.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_config.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_run.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_bench.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_sweep.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_report.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_regress.cpp
  ${CMAKE_CURRENT_LIST_DIR}/cmd_slurm.cpp)
target_include_directories(asaa PRIVATE ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa PRIVATE asaa_scenarios asaa_config CLI11::CLI11)
target_link_libraries(asaa PRIVATE asaa_report asaa_bench asaa_experiment asaa_python)
set_target_properties(asaa PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR})
asaa_target_defaults(asaa)
