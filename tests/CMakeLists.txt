find_package(GTest REQUIRED)
find_package(benchmark REQUIRED)
asaa_test_pch()

# core/ isolation: includes (and links) nothing but Eigen and the standard library
add_test(NAME core_isolation
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${PROJECT_SOURCE_DIR}/core
          -DCORE_LINKS_FILE=${PROJECT_BINARY_DIR}/core_links.txt
          -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)

# sim/ includes nothing from scenarios/ or tools/ (docs/ARCHITECTURE.md "Layers")
add_test(NAME sim_arrows
  COMMAND ${CMAKE_COMMAND} -DSIM_DIR=${PROJECT_SOURCE_DIR}/sim -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)

# the checks themselves catch what they forbid (fixtures in tests/data/arrows/)
add_test(NAME sim_arrows_catch
  COMMAND ${CMAKE_COMMAND} -DSIM_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/arrows/sim -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)
set_tests_properties(sim_arrows_catch PROPERTIES PASS_REGULAR_EXPRESSION
  "bad\\.hpp: #include <core/map/local_map\\.hpp>.*bad\\.hpp: #include <scenarios/episode\\.hpp>")
add_test(NAME core_isolation_catch
  COMMAND ${CMAKE_COMMAND} -DCORE_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/arrows/core -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)
set_tests_properties(core_isolation_catch PROPERTIES PASS_REGULAR_EXPRESSION
  "bad\\.hpp: #include <sim/physics/world\\.hpp>.*bad\\.hpp: #include <yaml-cpp/yaml\\.h>")

# every document a comment or a page cites exists, with the cited section
# (the rules, and what lives outside on purpose: tests/doc_refs_test.py)
add_test(NAME doc_refs COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_refs_test.py ${PROJECT_SOURCE_DIR})
# the check fails on the probes (tests/data/doc_refs/), and reports each broken
# reference of bad.hpp and bad.md and none of good.md
set(asaa_doc_probes tests/data/doc_refs/bad.hpp tests/data/doc_refs/bad.md tests/data/doc_refs/good.md)
add_test(NAME doc_refs_catch
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_refs_test.py ${PROJECT_SOURCE_DIR} ${asaa_doc_probes})
set_tests_properties(doc_refs_catch PROPERTIES WILL_FAIL TRUE)
add_test(NAME doc_refs_catch_each
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/doc_refs_test.py ${PROJECT_SOURCE_DIR} ${asaa_doc_probes})
set_tests_properties(doc_refs_catch_each PROPERTIES
  PASS_REGULAR_EXPRESSION "bad\\.hpp:2: cites [A-Z]+\\.md, which is not in the repository.*bad\\.hpp:3: cites docs/NO_SUCH_PAGE\\.md.*bad\\.hpp:4: docs/ARCHITECTURE\\.md has no section.*bad\\.hpp:5: results/README\\.md has no section \"The paper's claims nowhere\".*bad\\.hpp:7: FIDELITY\\.md has no row 999.*bad\\.md:3: link to missing_page\\.md.*bad\\.md:4: link to [^\n]*no_such_picture\\.png.*7 broken document reference"
  FAIL_REGULAR_EXPRESSION "good\\.md:")

# tools/: cli -> report -> experiment and bench -> experiment, nothing back
add_test(NAME tools_arrows
  COMMAND ${CMAKE_COMMAND} -DTOOLS_DIR=${PROJECT_SOURCE_DIR}/tools -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)
# the probe (tests/data/arrows/tools/): the check fails on it, naming every
# include that points back
add_test(NAME tools_arrows_fail
  COMMAND ${CMAKE_COMMAND} -DTOOLS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/arrows/tools -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)
set_tests_properties(tools_arrows_fail PROPERTIES WILL_FAIL TRUE)
add_test(NAME tools_arrows_catch
  COMMAND ${CMAKE_COMMAND} -DTOOLS_DIR=${CMAKE_CURRENT_SOURCE_DIR}/data/arrows/tools -P ${PROJECT_SOURCE_DIR}/cmake/CheckCoreIsolation.cmake)
set_tests_properties(tools_arrows_catch PROPERTIES PASS_REGULAR_EXPRESSION
  "experiment/bad\\.hpp: #include <tools/report/report\\.hpp>.*experiment/bad\\.hpp: #include <tools/bench/bench\\.hpp>.*experiment/bad\\.hpp: #include <tools/cli/commands\\.hpp>.*report/bad\\.hpp: #include <tools/bench/bench\\.hpp>.*report/bad\\.hpp: #include <tools/cli/commands\\.hpp>.*bench/bad\\.hpp: #include <tools/report/report\\.hpp>.*bench/bad\\.hpp: #include <tools/cli/commands\\.hpp>")

include(${CMAKE_CURRENT_SOURCE_DIR}/core/perception/perception.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/gaze/gaze.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/map/map.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/planning/planning.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/control/control.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/core/pipeline.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sim.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/io/io.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/config/config.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/physics/physics.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/render/render.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/sensors/sensors.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/meters/meters.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/sim/video/video.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/scenarios/scenarios.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/integration/integration.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/bench/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/experiment/experiment.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/report/report.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/bench/bench.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/cli/cli.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/tools/python/python.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/fuzz/fuzz.cmake)
include(${CMAKE_CURRENT_SOURCE_DIR}/slurm/slurm.cmake)

# Scratch files: every test gets TMPDIR (and gtest's TEST_TMPDIR) inside the
# build tree, emptied before the suite; after it, test_scratch_left_empty fails
# when a test left anything there (tests/testing/scratch_dir.hpp cleans up).
set(ASAA_TEST_SCRATCH ${PROJECT_BINARY_DIR}/test-tmp)
get_property(asaa_all_tests DIRECTORY PROPERTY TESTS)
add_test(NAME test_scratch_setup
  COMMAND sh -c "rm -rf '${ASAA_TEST_SCRATCH}' && mkdir -p '${ASAA_TEST_SCRATCH}'")
add_test(NAME test_scratch_left_empty
  COMMAND sh -c "left=$(ls -A '${ASAA_TEST_SCRATCH}') && test -z \"$left\" || { echo \"tests left files in ${ASAA_TEST_SCRATCH}: $left\"; exit 1; }")
set_tests_properties(test_scratch_setup PROPERTIES FIXTURES_SETUP asaa_scratch)
set_tests_properties(test_scratch_left_empty PROPERTIES FIXTURES_CLEANUP asaa_scratch)
set_property(TEST ${asaa_all_tests} APPEND PROPERTY ENVIRONMENT
  TMPDIR=${ASAA_TEST_SCRATCH} TEST_TMPDIR=${ASAA_TEST_SCRATCH})
set_property(TEST ${asaa_all_tests} APPEND PROPERTY FIXTURES_REQUIRED asaa_scratch)

# tools/test --sanitize builds only the test programs (label "program"), not
# the asaa binary that the CLI, sweep, report and regression tests drive
get_property(asaa_test_programs GLOBAL PROPERTY ASAA_TEST_PROGRAMS)
add_custom_target(test_programs DEPENDS ${asaa_test_programs})
