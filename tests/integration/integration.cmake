# tests/integration: closed-loop tests on the real engines
asaa_test(closed_loop_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/closed_loop_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration UNSANITIZED)
asaa_test(honesty_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/honesty_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration UNSANITIZED)
asaa_test(collision_causes_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/collision_causes_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration)
asaa_test(registration_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/registration_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration UNSANITIZED)
asaa_test(invariants_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/invariants_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration UNSANITIZED)
asaa_test(property_sweep_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/property_sweep_test.cpp
  LIBS asaa_scenarios TIMEOUT 900 LABELS integration UNSANITIZED)
# it drives the built binary: normal pass only (the sanitizer build has no ASan asaa)
if(TARGET property_sweep_test)
  target_compile_definitions(property_sweep_test PRIVATE ASAA_BINARY="$<TARGET_FILE:asaa>")
  add_dependencies(property_sweep_test asaa)
endif()
asaa_test(free_space_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/free_space_test.cpp
  LIBS asaa_scenarios TIMEOUT 600 LABELS integration UNSANITIZED)
