# The arrows of the architecture (DESIGN.md): sim/ is the simulated world
# and its meters; it includes nothing from scenarios/ (the tasks that use
# it) or tools/ (the command line). A CTest test:
#   cmake -DSIM_DIR=... -P CheckSimArrows.cmake

if(CMAKE_SCRIPT_MODE_FILE AND SIM_DIR)
  file(GLOB_RECURSE files "${SIM_DIR}/*.hpp" "${SIM_DIR}/*.cpp" "${SIM_DIR}/*.h" "${SIM_DIR}/*.cc")
  set(violations "")
  foreach(f ${files})
    file(STRINGS "${f}" lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX MATCH "[<\"]([^>\"]+)[>\"]" m "${line}")
      if(CMAKE_MATCH_1 MATCHES "^(scenarios|tools)/")
        list(APPEND violations "${f}: #include \"${CMAKE_MATCH_1}\"")
      endif()
    endforeach()
  endforeach()
  if(violations)
    string(REPLACE ";" "\n  " msg "${violations}")
    message(FATAL_ERROR "sim/ may not include scenarios/ or tools/:\n  ${msg}")
  endif()
endif()
