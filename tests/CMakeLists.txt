find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)

# core/ isolation: includes (and links) nothing but Eigen and the standard library
add_test(NAME core_isolation
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/core
          -DCORE_LINKS_FILE=${PROJECT_BINARY_DIR}/core_links.txt
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)

include(${CMAKE_CURRENT_SOURCE_DIR}/core/sense.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/map.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/avoid.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/config.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/physics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sensors.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/loop.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/video.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenarios/scenarios.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/integration/integration.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/tools.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm.cmake)
