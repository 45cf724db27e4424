# The pedestrian street (paper Sec. V-A): fly from one end of the 50 m street
# to the other among pedestrians walking both ways. Every key not written
# here keeps its documented default (`tools/asaa config dump scenarios/street.yaml`).
world: worlds/street.yaml
paradigm: asaa
task:
  type: street
  start_W: [2.0, 0.0, 1.5]
  start_yaw_deg: 0
  goal_W: [48.0, 0.0, 1.5]
  goal_tolerance_m: 0.6
  timeout_s: 150
