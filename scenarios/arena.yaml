# The owl and the rat (paper Sec. V-A): in a 6 m x 6 m arena with static and
# dynamic obstacles, the goal escapes to a random position on the far side
# whenever the robot comes within the capture radius. The paper counts 100
# goal changes per paradigm; experiments/paper.yaml runs 10 seeds x 10 goal
# changes (task.goal_changes below is the default for a single run).
world: worlds/arena.yaml
paradigm: asaa
task:
  type: arena
  start_W: [-2.0, -2.0, 1.2]
  start_yaw_deg: 45
  goal_W: [2.2, -2.0, 1.2]
  capture_radius_m: 0.6
  goal_changes: 25
  arena_centre_W: [0.0, 0.0]
  arena_half_size_m: 3.0
  goal_margin_m: 0.6
  goal_min_radius_m: 1.2
  timeout_s: 300
