# tests/fuzz: the configuration loader and --set parser under libFuzzer.
# config_fuzz_replay (any compiler) replays the committed corpus in every
# test run; config_fuzz (clang, -DASAA_FUZZ=ON, built by tools/fuzz) searches
# for new inputs, with our loader compiled in so its coverage guides the search.
set(ASAA_FUZZ_CORPUS ${PROJECT_SOURCE_DIR}/tests/data/fuzz/config)
add_executable(config_fuzz_replay ${CMAKE_CURRENT_LIST_DIR}/config_fuzz.cpp
  ${CMAKE_CURRENT_LIST_DIR}/replay_main.cpp)
target_link_libraries(config_fuzz_replay PRIVATE asaa_config asaa_core)
asaa_target_defaults(config_fuzz_replay)
add_test(NAME config_fuzz_replay COMMAND config_fuzz_replay ${ASAA_FUZZ_CORPUS})
set_tests_properties(config_fuzz_replay PROPERTIES TIMEOUT 300 LABELS program
  PASS_REGULAR_EXPRESSION "every property held")
set_property(GLOBAL APPEND PROPERTY ASAA_TEST_PROGRAMS config_fuzz_replay)
if(ASAA_FUZZ)
  add_executable(config_fuzz ${CMAKE_CURRENT_LIST_DIR}/config_fuzz.cpp
    ${PROJECT_SOURCE_DIR}/sim/yaml_config.cpp)
  target_include_directories(config_fuzz PRIVATE ${PROJECT_SOURCE_DIR})
  target_link_libraries(config_fuzz PRIVATE yaml-cpp asaa_core)
  target_compile_options(config_fuzz PRIVATE -fsanitize=fuzzer,address,undefined -fno-omit-frame-pointer -g)
  target_link_options(config_fuzz PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
