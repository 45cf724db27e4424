# sim/io: asaa_sim_io, how the program talks to the system: child
# processes (ffmpeg, a sweep's runs, sbatch), whole files read and written
# atomically, and JSON. The standard library only; used by sim/ and tools/.
add_library(asaa_sim_io STATIC
  ${CMAKE_CURRENT_LIST_DIR}/process.cpp
  ${CMAKE_CURRENT_LIST_DIR}/file.cpp
  ${CMAKE_CURRENT_LIST_DIR}/json.cpp)
target_include_directories(asaa_sim_io PUBLIC ${PROJECT_SOURCE_DIR})
asaa_target_defaults(asaa_sim_io)
