# The CI regression sweep (`tools/asaa regress experiments/ci.yaml`, run by
# tools/test): short seeded episodes, a few minutes on 2 cores, compared
# with experiments/ci-baseline.json (per scenario x paradigm sums of
# collisions, collisions while moving, crashes; any failed run fails).
# Refresh the baseline deliberately: `tools/asaa regress experiments/ci.yaml --update-baseline`.
name: ci
description: "CI regression: short street and arena episodes, every paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2]
    sets: ["task.goal_W=[16.0, 0.0, 1.5]", "task.timeout_s=40"]
  - file: scenarios/arena.yaml
    seeds: [1]
    sets: ["task.goal_changes=5", "task.timeout_s=60"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
jobs: 2
regress:
  # a sum over a group's runs regresses when now > baseline + max(2, 0.5 x baseline):
  # other CPUs shift trajectories by a few events, a real regression does more
  abs_tolerance: 2
  rel_tolerance: 0.5
