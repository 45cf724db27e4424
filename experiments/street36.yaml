# The pedestrian street over 36 seeds per paradigm (the paper's 12 runs are
# too few to tell the paradigms apart on this street: over seeds 13-36 the
# collisions of one paradigm alone swing by a factor of several against
# seeds 1-12). Same crowds for every paradigm (paired by seed).
# `tools/asaa sweep experiments/street36.yaml --jobs 2 --out results/street36`
name: street36
description: "Pedestrian street, 36 seeds per paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 36}
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
jobs: 2
