cmake_minimum_required(VERSION 3.22)
project(asaa_sim VERSION 0.1.0 LANGUAGES C CXX)

option(ASAA_BUILD_TESTS "Build the GoogleTest suite" ON)
option(ASAA_BUILD_BENCHMARKS "Build the Google Benchmark programs" ON)
option(ASAA_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(ASAA_WERROR "Treat warnings as errors" OFF)
option(ASAA_FUZZ "Build the libFuzzer targets (clang only; tools/fuzz)" OFF)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
# the libraries also link into the Python module asaa._asaa (tools/python):
# position-independent, and calls within a library still inlined
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fno-semantic-interposition>)
endif()
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

include(cmake/AsaaOptions.cmake)
include(cmake/CheckCoreIsolation.cmake)
asaa_check_core_isolation(${CMAKE_SOURCE_DIR}/core)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
find_package(AsaaOpenCV REQUIRED COMPONENTS core imgproc calib3d)
find_package(Threads REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ODE REQUIRED IMPORTED_TARGET ode)
pkg_check_modules(BULLET REQUIRED IMPORTED_TARGET bullet)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)

# the git revision, for `asaa --version` and metrics.json: asaa::GitRevision()
# (scenarios/revision.hpp) in a source written at every build, rewritten only
# when the revision changed (not at configure time, which left it stale)
set(ASAA_REVISION_SOURCE ${CMAKE_BINARY_DIR}/generated/asaa_revision.cpp)
add_custom_target(asaa_revision
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUT=${ASAA_REVISION_SOURCE}
          -P ${CMAKE_SOURCE_DIR}/cmake/AsaaRevision.cmake
  BYPRODUCTS ${ASAA_REVISION_SOURCE}
  COMMENT "git revision"
  VERBATIM)

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(scenarios)
add_subdirectory(tools)
include(examples/policies/policies.cmake)

if(ASAA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
