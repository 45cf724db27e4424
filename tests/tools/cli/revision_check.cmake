# cmake -DASAA=... -DSOURCE_DIR=... -P revision_check.cmake: `asaa --version`
# names the revision of the checkout it was built from (git describe), not
# the one CMake was configured at
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE revision
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT revision)
  set(revision "unknown")
endif()
execute_process(COMMAND ${ASAA} --version OUTPUT_VARIABLE out OUTPUT_STRIP_TRAILING_WHITESPACE
  RESULT_VARIABLE rc)
if(NOT rc EQUAL 0 OR NOT out STREQUAL "asaa ${revision}")
  message(FATAL_ERROR "asaa --version: expected \"asaa ${revision}\", got \"${out}\" (exit ${rc})")
endif()
