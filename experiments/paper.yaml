# The paper's protocol (Sec. V-A): four paradigms on the same crowds.
#   street: 12 seeds per paradigm, the paper's 12 runs (one seed = one crowd,
#           the same for every paradigm, so comparisons are paired by seed);
#   arena:  4 seeds x 25 goal changes (scenarios/arena.yaml) = the paper's
#           100 goal changes per paradigm.
# `tools/asaa sweep experiments/paper.yaml --jobs 2` writes results/paper/;
# `tools/asaa report results/paper` adds summary.md and figures/.
name: paper
description: "The paper's comparison: pedestrian street (12 runs) and owl-and-rat arena (100 goal changes) per paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 12}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 4}
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
jobs: 2
