# tests/tools/bench/bench.cmake: the scaling study's points and refusals;
# `asaa bench --scaling` in a tiny configuration (structure and invariants of
# its JSON, never a time)
asaa_test(tools_scaling_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/scaling_test.cpp LIBS asaa_bench)
add_test(NAME bench_scaling_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/bench_scaling_test.py $<TARGET_FILE:asaa>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_scaling_test PROPERTIES TIMEOUT 300)
# bench --against: the outcomes compared and the paired ratios (synthetic
# pairs); then the built binary against itself (the same outcomes in every
# pair, the refusals)
asaa_test(tools_against_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/against_test.cpp LIBS asaa_bench)
add_test(NAME bench_against_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/bench_against_test.py $<TARGET_FILE:asaa>
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(bench_against_test PROPERTIES TIMEOUT 300)
