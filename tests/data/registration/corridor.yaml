# Registration check (tests/integration/registration_test.cpp): fly the
# corridor at cruise speed on ideal stereo depth with the detector off, so
# that what the map gets wrong comes from pose, head angle, time sync and
# extrinsics alone.
world: tests/data/registration/corridor_world.yaml
paradigm: asaa
task:
  type: street
  start_W: [1.0, 0.0, 1.5]
  start_yaw_deg: 0
  goal_W: [20.0, 0.0, 1.5]
  goal_tolerance_m: 0.6
  timeout_s: 40
planner: {speed_mps: 1.5}
stereo: {mode: ideal}
detector: {enabled: false}
