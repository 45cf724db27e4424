# The report's tests (tests/tools/report/report_browser_test.py, report_html_test.py):
# the first 16 m of the street, seed 1, every paradigm, with collision clips
# (about 15 s on 2 cores; every paradigm collides there at least once).
name: report_tiny
description: "Report test: 16 m of the street, seed 1, every paradigm, collision clips"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1]
    sets: ["task.goal_W=[16.0, 0.0, 1.5]", "task.timeout_s=40"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
jobs: 2
clips:
  max_per_run: 2
  size: 480x270
