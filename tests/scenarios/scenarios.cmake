# tests/scenarios: the episode's task logic and its resolved configuration
asaa_test(episode_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/episode_test.cpp
  LIBS asaa_scenarios LABELS integration)
asaa_test(scenario_config_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/scenario_config_test.cpp
  LIBS asaa_scenarios)
