# a world whose pedestrian spawn box is inverted in y (min above max)
name: inverted_world
bounds:
  min: [-10.0, -10.0]
  max: [10.0, 10.0]
pedestrian_groups:
  - name: walkers
    count: 2
    spawn: {min: [-5.0, 2.0], max: [-4.0, -2.0]}
    goal: {min: [4.0, -2.0], max: [5.0, 2.0]}
