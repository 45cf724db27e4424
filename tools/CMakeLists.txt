# tools/: the `asaa` command line (cli/) over its libraries, with the arrows
# cli -> report -> experiment and bench -> experiment, nothing back (the
# include check: cmake/CheckCoreIsolation.cmake -DTOOLS_DIR, test tools_arrows)
include(${CMAKE_CURRENT_SOURCE_DIR}/experiment/experiment.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/report/report.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/python/python.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/cli/cli.cmake)

# the same arrows between the targets: no library links one above it
foreach(pair "asaa_experiment;asaa_report" "asaa_experiment;asaa_bench" "asaa_report;asaa_bench"
             "asaa_bench;asaa_report")
  list(GET pair 0 from)
  list(GET pair 1 to)
  if(TARGET ${from})
    get_target_property(links ${from} LINK_LIBRARIES)
  else()
    set(links "")
  endif()
  if(to IN_LIST links)
    message(FATAL_ERROR "${from} links ${to}: the arrows of tools/ are cli -> report -> experiment, bench -> experiment")
  endif()
endforeach()
