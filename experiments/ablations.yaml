# Ablations of the ASAA system (asaa, with yaw_velocity as the paired
# reference on the same crowds): unseen space planned as free, each gaze
# cost weight lambda_i set to zero in turn, time synchronisation off, no rotation-rate limit (gaze and servo),
# camera field of view 60/80/100 deg, pedestrian density x0.5/x1/x2.
name: ablations
description: "Ablations: gaze costs, time sync, rate limit, field of view, crowd density"
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 1, count: 6}
  - file: scenarios/arena.yaml
    seeds: {first: 1, count: 2}
paradigms: [asaa, yaw_velocity]
variants:
  - {name: base}
  - {name: unknown_free, sets: ["planner.unknown_space=free"]}
  - {name: lambda1_0, sets: ["gaze.lambda1=0"]}
  - {name: lambda2_0, sets: ["gaze.lambda2=0"]}
  - {name: lambda3_0, sets: ["gaze.lambda3=0"]}
  - {name: lambda4_0, sets: ["gaze.lambda4=0"]}
  - {name: lambda5_0, sets: ["gaze.lambda5=0"]}
  - {name: no_time_sync, sets: ["use_time_sync=false"]}
  - {name: no_rate_limit, sets: ["gaze_rate_max_rad_s=100"]}
  - {name: fov_60, sets: ["camera.fov_deg=60"]}
  - {name: fov_80, sets: ["camera.fov_deg=80"]}
  - {name: fov_100, sets: ["camera.fov_deg=100"]}
  - {name: density_x0.5, sets: ["world.density_scale=0.5"]}
  - {name: density_x1, sets: ["world.density_scale=1"]}
  - {name: density_x2, sets: ["world.density_scale=2"]}
jobs: 2
