# A quick look at the comparison (about two minutes with --jobs 2): the whole
# street with 3 crowds, and the arena with 2 crowds x 5 goal changes (each
# episode ends at its 5th goal; the timeout is a guard only).
# Every run records a clip of each of its first 3 collision encounters
# (runs/<id>/clips/), linked from `tools/asaa report`'s report.html.
# Both gaze cost forms, as in experiments/paper.yaml: "authors" runs the
# multi-objective paradigms and shares the velocity paradigms' runs of "paper".
# Three street seeds are too few for any verdict on the paper's claims (a
# verdict needs 10 pairs): the report says "not enough runs to tell".
# The README's first command: `tools/asaa sweep experiments/quick.yaml`.
name: quick
description: "Quick comparison: street (3 seeds) and arena (2 seeds x 5 goal changes) per paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2, 3]
  - file: scenarios/arena.yaml
    seeds: [1, 2]
    sets: ["task.goal_changes=5", "task.timeout_s=600"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
variants:
  - name: paper
  - name: authors
    sets: ["gaze.cost_form=authors"]
    paradigms: [asaa, yaw_planned]
    share_from: paper
jobs: 2
clips:
  max_per_run: 3
  size: 640x360
