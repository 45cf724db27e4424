# The paper's protocol at a size where a verdict can be drawn: 36 street
# seeds (the paper ran 12) and 30 arena seeds x 10 goal changes = 300 goal
# changes per paradigm (the paper: 100), both gaze cost forms. The
# "authors" variant runs the multi-objective paradigms only and pairs them
# against the "paper" variant's velocity paradigms, which the form does not
# change (share_from). 396 runs, 59 minutes with --jobs 2 here (the machine
# also building).
#   tools/asaa sweep experiments/paper_large.yaml --jobs 2 --out results/paper_large
#   tools/asaa report results/paper_large
name: paper_large
description: "The paper's comparison at 36 street seeds and 300 arena goal changes per paradigm, printed and authors' gaze forms"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 36}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 30}
    sets: ["task.goal_changes=10", "task.timeout_s=900"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
variants:
  - name: paper
  - name: authors
    sets: ["gaze.cost_form=authors"]
    paradigms: [asaa, yaw_planned]
    share_from: paper
jobs: 2
