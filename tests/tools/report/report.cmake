# tests/tools/report: the report, the paper's claims and
# report.html.
asaa_test(tools_report_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/report_test.cpp LIBS asaa_report)
# the paper's claims and their verdict rule; the report page's encoders
asaa_test(tools_claims_test SOURCES ${CMAKE_CURRENT_LIST_DIR}/claims_test.cpp LIBS asaa_report)
# report.html (tools/report/report_html.hpp): a tiny sweep with collision clips and
# its report (the fixture, ~20 s), opened in headless Chromium from file://;
# made twice byte-identical but for its generated line; rendered without
# clips and with failed runs
add_test(NAME report_tiny_sweep
  COMMAND ${CMAKE_COMMAND} -E env sh -c "rm -rf '${PROJECT_BINARY_DIR}/report-tiny' && '$<TARGET_FILE:asaa>' sweep tests/data/report/tiny.yaml --jobs 2 --out '${PROJECT_BINARY_DIR}/report-tiny' >/dev/null && '$<TARGET_FILE:asaa>' report '${PROJECT_BINARY_DIR}/report-tiny'"
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_tiny_sweep PROPERTIES FIXTURES_SETUP report_tiny TIMEOUT 300)
add_test(NAME report_browser_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/report_browser_test.py ${PROJECT_BINARY_DIR}/report-tiny
          --screenshot ${PROJECT_BINARY_DIR}/report-tiny/report_screenshot.png
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_browser_test PROPERTIES FIXTURES_REQUIRED report_tiny TIMEOUT 180)
add_test(NAME report_html_test
  COMMAND /usr/bin/python3 ${CMAKE_CURRENT_LIST_DIR}/report_html_test.py $<TARGET_FILE:asaa>
          ${PROJECT_BINARY_DIR}/report-tiny ${PROJECT_BINARY_DIR}/report-html-test
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(report_html_test PROPERTIES FIXTURES_REQUIRED report_tiny TIMEOUT 300)
