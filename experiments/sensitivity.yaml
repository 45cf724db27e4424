# What decides the comparison of asaa against yaw_velocity (issue 28): each
# row of the report's forest plot (figures/forest.png) is one variant's
# paired change of collisions while moving, with its 95% interval and the
# sign-flip p, beside the paper's figure.
#
#   the gaze form:  paper (as printed), authors (the authors' code), each of
#                   the authors' five terms alone on top of the paper form,
#                   lambda3 = 0, the printed half-FOV SUD hit rule, and the
#                   authors' simulation coefficients (lambda2 0.8) on the
#                   paper form. These change asaa only: they run asaa and
#                   pair it against variant paper's yaw_velocity (share_from).
#   the unknowns of the paper's Gazebo setup (both paradigms): ideal sensing,
#                   the authors' 62 deg CAMERA_H_FOV, a cruise speed of 0.8
#                   m/s (the authors' MAX_V_XY; timeout 300 s to match), a
#                   pedestrian's contact that only counts (a kinematic
#                   actor), one hit to occupy a voxel (the default is the authors' two); on the
#                   street, pedestrian density x0.5 and x2 and walkers at
#                   0.5-1.0 m/s; in the arena, walkers at 0.3-0.5 m/s
#                   (the real-world ground robots) and 2 or 6 walkers.
#
# No variant is tuned toward the paper: each value comes from the paper's
# text, the authors' code, or is a plausible unknown named in FIDELITY.md.
# Street 36 seeds, arena 10 seeds x 10 goal changes: about 1,240 runs, 3.5
# hours of CPU (1.8 h with --jobs 2 here); resumable with --resume. Runs go
# scenario by scenario, variants in this order.
#   tools/asaa sweep experiments/sensitivity.yaml --jobs 2 --out results/sensitivity
#   tools/asaa report results/sensitivity
name: sensitivity
description: "Sensitivity of asaa against yaw_velocity: gaze forms and the unknowns of the paper's setup"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 36}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 10}
    sets: ["task.goal_changes=10", "task.timeout_s=900"]
paradigms: [asaa, yaw_velocity]
variants:
  - name: paper
  - name: authors
    sets: ["gaze.cost_form=authors"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_f1
    sets: ["gaze.f1_target=chosen_primitive"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_f2
    sets: ["gaze.f2_form=authors"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_f3
    sets: ["gaze.f3_form=authors"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_sud_miss
    sets: ["sud.miss_form=authors"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_sud_hit
    sets: ["sud.hit_rule=authors"]
    paradigms: [asaa]
    share_from: paper
  - name: lambda3_0
    sets: ["gaze.lambda3=0"]
    paradigms: [asaa]
    share_from: paper
  - name: half_fov
    sets: ["sud.hit_rule=half_fov"]
    paradigms: [asaa]
    share_from: paper
  - name: authors_coefficients
    sets: ["gaze.lambda2=0.8"]
    paradigms: [asaa]
    share_from: paper
  - name: count_only
    sets: ["physics.pedestrian_contact=count_only"]
  - name: ideal_sensing
    sets: ["stereo.mode=ideal", "detector.miss_prob_near=0", "detector.miss_prob_per_m=0",
           "detector.occlusion_miss_gain=0", "detector.jitter_px=0", "detector.false_positive_rate=0"]
  - name: fov62
    sets: ["camera.fov_deg=62"]
  - name: cruise_0.8
    sets: ["planner.speed_mps=0.8", "task.timeout_s=300"]
  - name: occupied_one_hit
    sets: ["map.occupied_threshold=0"]
  - name: density_x0.5
    scenarios: [street]
    sets: ["world.density_scale=0.5"]
  - name: density_x2
    scenarios: [street]
    sets: ["world.density_scale=2"]
  - name: walkers_0.5-1.0
    scenarios: [street]
    sets: ["world.pedestrian_groups[0].speed_max_mps=1.0", "world.pedestrian_groups[1].speed_max_mps=1.0"]
  - name: walkers_0.3-0.5
    scenarios: [arena]
    sets: ["world.pedestrian_groups[0].speed_min_mps=0.3", "world.pedestrian_groups[0].speed_max_mps=0.5",
           "world.pedestrian_groups[1].speed_min_mps=0.3", "world.pedestrian_groups[1].speed_max_mps=0.5",
           "world.pedestrian_groups[2].speed_min_mps=0.3", "world.pedestrian_groups[2].speed_max_mps=0.5",
           "world.pedestrian_groups[3].speed_min_mps=0.3", "world.pedestrian_groups[3].speed_max_mps=0.5"]
  - name: walkers_2
    scenarios: [arena]
    sets: ["world.pedestrian_groups[1].count=0", "world.pedestrian_groups[3].count=0"]
  - name: walkers_6
    scenarios: [arena]
    sets: ["world.pedestrian_groups[0].count=2", "world.pedestrian_groups[2].count=2"]
jobs: 2
