# a world with one bad value, for the `asaa config check` CLI test
name: bad_world
bounds:
  min: [-10.0, -10.0]
  max: [10.0, 10.0]
pedestrian_groups:
  - count: 5
    spawn: {min: [0.0, 0.0], max: [1.0, 1.0]}
    goal: {min: [5.0, 5.0], max: [6.0, 6.0]}
  - count: 5
    speed_max_mps: fast
    spawn: {min: [0.0, 0.0], max: [1.0, 1.0]}
    goal: {min: [5.0, 5.0], max: [6.0, 6.0]}
