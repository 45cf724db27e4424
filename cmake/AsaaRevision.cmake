# cmake -DSOURCE_DIR=... -DOUT=... -P AsaaRevision.cmake: writes OUT, a C++
# source defining asaa::GitRevision() as `git describe --always --dirty
# --tags` of SOURCE_DIR ("unknown" outside a git checkout). Run at every
# build (target asaa_revision), it rewrites OUT only when the revision
# changed, so metrics.json and `asaa --version` name the commit the binary
# was built from, and an unchanged revision rebuilds nothing.
execute_process(COMMAND git describe --always --dirty --tags
  WORKING_DIRECTORY ${SOURCE_DIR} OUTPUT_VARIABLE revision
  OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
if(NOT revision)
  set(revision "unknown")
endif()
set(text "// Written by cmake/AsaaRevision.cmake at build time.\n#include \"scenarios/revision.hpp\"\nconst char* asaa::GitRevision() { return \"${revision}\"; }\n")
set(old "")
if(EXISTS ${OUT})
  file(READ ${OUT} old)
endif()
if(NOT old STREQUAL text)
  file(WRITE ${OUT} "${text}")
endif()
