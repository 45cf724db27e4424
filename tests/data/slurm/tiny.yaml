# The Slurm test's experiment (tests/slurm/slurm_test.sh): 9 short street
# runs, 3 per array task, each a few seconds, so a task can be cancelled
# between its runs; it exercises the submission, not the flights.
name: slurm_tiny
description: "Slurm test: 3 seeds x 3 paradigms, 6 s of the street each"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2, 3]
    sets: ["task.timeout_s=6"]
paradigms: [asaa, rotating_velocity, yaw_velocity]
jobs: 2
