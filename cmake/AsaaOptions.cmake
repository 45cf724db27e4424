# Warnings, sanitizers and helpers shared by every target.

function(asaa_target_defaults target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wshadow
    -Wnon-virtual-dtor -Wcast-align -Woverloaded-virtual)
  if(ASAA_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(ASAA_SANITIZE)
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer)
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
  endif()
endfunction()

# The flags of a test's own sources (asaa_test and the shared header below).
function(asaa_test_flags target)
  target_compile_definitions(${target} PRIVATE ASAA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  asaa_target_defaults(${target})
  # a test's own sources at -O1: half the compile time of -O3; the code under
  # test is in the libraries, built at the build type's level
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${target} PRIVATE -O1)
  endif()
endfunction()

# One precompiled header for every test: GoogleTest, Eigen and the standard
# headers most tests include, parsed once instead of in each test source
# (each test uses it through REUSE_FROM, so its flags are the tests' flags).
function(asaa_test_pch)
  add_library(asaa_test_pch OBJECT ${CMAKE_SOURCE_DIR}/tests/testing/pch.cpp)
  target_link_libraries(asaa_test_pch PRIVATE GTest::gtest GTest::gmock Eigen3::Eigen)
  asaa_test_flags(asaa_test_pch)
  # compiled as the test executables are (the libraries are PIC, CMakeLists.txt)
  set_target_properties(asaa_test_pch PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_precompile_headers(asaa_test_pch PRIVATE <algorithm> <cmath> <filesystem> <map> <random> <string>
    <vector> <Eigen/Core> <Eigen/Geometry> <gmock/gmock.h> <gtest/gtest.h>)
endfunction()

# asaa_test(NAME SOURCES ... LIBS ... [UNSANITIZED]): one GoogleTest executable,
# registered with CTest. UNSANITIZED: not built in the sanitizer build (a
# closed-loop suite of 3-5 min under ASan, or a test that drives the asaa binary).
function(asaa_test name)
  cmake_parse_arguments(T "UNSANITIZED" "TIMEOUT" "SOURCES;LIBS;LABELS" ${ARGN})
  if(ASAA_SANITIZE AND T_UNSANITIZED)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gmock GTest::gtest_main)
  asaa_test_flags(${name})
  set_target_properties(${name} PROPERTIES POSITION_INDEPENDENT_CODE OFF)
  target_precompile_headers(${name} REUSE_FROM asaa_test_pch)
  add_test(NAME ${name} COMMAND ${name} WORKING_DIRECTORY ${CMAKE_SOURCE_DIR})
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 300)
  endif()
  # label "program": a test program of its own, which the sanitizer pass
  # builds and runs (tools/test --sanitize); the others drive the asaa binary
  set_tests_properties(${name} PROPERTIES TIMEOUT ${T_TIMEOUT} LABELS "program;${T_LABELS}")
  set_property(GLOBAL APPEND PROPERTY ASAA_TEST_PROGRAMS ${name})
endfunction()

# asaa_bench(NAME SOURCES ... LIBS ...): one Google Benchmark program (not a test).
function(asaa_bench name)
  if(NOT ASAA_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark benchmark::benchmark_main)
  target_compile_definitions(${name} PRIVATE ASAA_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  asaa_target_defaults(${name})
endfunction()
