# a small valid world, for the `asaa config check|dump` CLI tests
name: good_world
bounds:
  min: [-10.0, -10.0]
  max: [10.0, 10.0]
objects:
  - type: cylinder
    position: [2.0, 0.0, 0.5]
    radius: 0.3
