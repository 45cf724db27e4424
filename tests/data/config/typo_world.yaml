# a world with a misspelt key, for the `asaa config check` CLI test
name: typo_world
bounds:
  min: [-10.0, -10.0]
  max: [10.0, 10.0]
density_scal: 2.0
