# A quick look at the comparison (about two minutes with --jobs 2): a 20 m
# stretch of the street with 2 crowds, and the arena with 8 goal changes.
# The README's first command: `tools/asaa sweep experiments/quick.yaml`.
name: quick
description: "Quick comparison: short street (2 seeds) and arena (1 seed, 8 goal changes) per paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2]
    sets: ["task.goal_W=[20.0, 0.0, 1.5]", "task.timeout_s=60"]
  - file: scenarios/arena.yaml
    seeds: [1]
    sets: ["task.goal_changes=8", "task.timeout_s=120"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
jobs: 2
