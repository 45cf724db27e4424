# The paper's protocol (Sec. V-A): four paradigms on the same crowds.
#   street: 12 seeds per paradigm, the paper's 12 runs (one seed = one crowd,
#           the same for every paradigm, so comparisons are paired by seed);
#   arena:  10 seeds x 10 goal changes = the paper's 100 goal changes per
#           paradigm, over 10 crowds instead of 4 x 25, so that the spread
#           between crowds shows in the confidence intervals. An episode
#           ends at its 10th goal change; the 900 s timeout only guards
#           against a robot that stays stuck (its run then reports fewer
#           goal_changes). A shorter timeout would cut most episodes
#           before their 10th goal (about 25 s of flight per goal here).
# Two gaze cost forms (FIDELITY rows 14-18): "paper", the forms as printed
# (the default), and "authors", the forms of the authors' code
# (gaze.cost_form=authors). The form changes only the multi-objective
# paradigms, so the "authors" variant runs asaa and yaw_planned and pairs
# them against the "paper" variant's velocity paradigms (share_from).
# `tools/asaa sweep experiments/paper.yaml --jobs 2` writes results/paper/;
# `tools/asaa report results/paper` adds summary.md and figures/.
name: paper
description: "The paper's comparison: pedestrian street (12 runs) and owl-and-rat arena (100 goal changes) per paradigm"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 12}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 10}
    sets: ["task.goal_changes=10", "task.timeout_s=900"]
paradigms: [asaa, rotating_velocity, yaw_planned, yaw_velocity]
variants:
  - name: paper
  - name: authors
    sets: ["gaze.cost_form=authors"]
    paradigms: [asaa, yaw_planned]
    share_from: paper
jobs: 2
