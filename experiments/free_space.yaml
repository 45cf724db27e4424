# map.free_space: the rays (the default, the authors' ray casting) against
# projective free space, paired by seed: the street over 36 seeds, the arena
# over 10 seeds of 10 goal changes, all four paradigms (results/README.md
# "Issue 33", FIDELITY.md row 60).
# `tools/asaa sweep experiments/free_space.yaml --jobs 2 --out results/free_space`
name: free_space
description: "map.free_space rays against projective: street 36 seeds, arena 10 seeds x 10 goals"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 36}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 10}
    sets: ["task.goal_changes=10", "task.timeout_s=900"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
variants:
  - name: rays
    sets: ["map.free_space=rays"]
  - name: projective
    sets: ["map.free_space=projective"]
jobs: 2
