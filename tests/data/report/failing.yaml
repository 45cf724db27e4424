# The report with failed runs and no clips (tests/tools/report/report_html_test.py):
# 2 s of the street for two paradigms, and the same with a thrown fault.
name: report_failing
description: "Report test: short street runs, half of them failing, no clips"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1]
    sets: ["task.timeout_s=2"]
  - file: scenarios/street.yaml
    name: street_fault
    seeds: [1]
    sets: ["task.timeout_s=2", "debug.fault=throw", "debug.fault_at_s=0.5"]
paradigms: [asaa, yaw_velocity]
jobs: 2
