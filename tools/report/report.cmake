# tools/report/report.cmake: asaa_report, `asaa report` (summary.md with
# bootstrap statistics, the figures through report_figures.py, report.html and
# the paper's claims). Links asaa_experiment only (the arrow report -> experiment).
add_library(asaa_report STATIC
  ${CMAKE_CURRENT_LIST_DIR}/report.cpp
  ${CMAKE_CURRENT_LIST_DIR}/report_html.cpp
  ${CMAKE_CURRENT_LIST_DIR}/claims.cpp)
target_include_directories(asaa_report PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(asaa_report PUBLIC asaa_experiment asaa_scenarios asaa_sim_io)
target_compile_definitions(asaa_report PRIVATE ASAA_SOURCE_DIR="${PROJECT_SOURCE_DIR}")  # finds report_figures.py
asaa_target_defaults(asaa_report)
