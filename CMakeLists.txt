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

# the git revision, for `asaa --version` and metrics.json
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${CMAKE_SOURCE_DIR} OUTPUT_VARIABLE ASAA_GIT_REVISION
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT ASAA_GIT_REVISION)
  set(ASAA_GIT_REVISION "unknown")
endif()

add_subdirectory(core)
add_subdirectory(sim)
add_subdirectory(scenarios)
add_subdirectory(tools)

if(ASAA_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
