# The owl-and-rat arena (paper Sec. V-A): 6 m x 6 m (inner faces at x, y = -3
# and +3), walls, two pillars, two boxes, and a few slow walkers crossing
# between the sides along two crossing corridors through the centre (desired
# 0.2-0.4 m/s, never above 0.52 m/s).
name: arena
bounds: {min: [-3.5, -3.5], max: [3.5, 3.5]}
ground_color: [0.50, 0.48, 0.44]
sky_color: [0.70, 0.80, 0.95]
light_direction: [-0.3, -0.2, -1.0]
density_scale: 1.0
objects:
  - {type: box, name: wall_west, position: [-3.1, 0.0, 1.25], size: [0.2, 6.4, 2.5], color: [0.75, 0.75, 0.72], texture: 1}
  - {type: box, name: wall_east, position: [3.1, 0.0, 1.25], size: [0.2, 6.4, 2.5], color: [0.75, 0.75, 0.72], texture: 1}
  - {type: box, name: wall_south, position: [0.0, -3.1, 1.25], size: [6.0, 0.2, 2.5], color: [0.72, 0.72, 0.75], texture: 2}
  - {type: box, name: wall_north, position: [0.0, 3.1, 1.25], size: [6.0, 0.2, 2.5], color: [0.72, 0.72, 0.75], texture: 2}
  - {type: cylinder, name: pillar, position: [-1.0, 1.0, 1.25], radius: 0.25, height: 2.5, color: [0.60, 0.55, 0.50], texture: 3}
  - {type: cylinder, name: pillar, position: [1.0, -1.0, 1.25], radius: 0.25, height: 2.5, color: [0.60, 0.55, 0.50], texture: 3}
  - {type: box, name: crate, position: [1.3, 1.4, 0.75], size: [0.6, 0.6, 1.5], yaw_deg: 20.0, color: [0.65, 0.50, 0.30], texture: 4}
  - {type: box, name: crate, position: [-1.4, -1.3, 0.6], size: [0.8, 0.5, 1.2], yaw_deg: -15.0, color: [0.65, 0.50, 0.30], texture: 4}
pedestrian_groups:
  - name: west_to_east
    count: 2
    speed_min_mps: 0.2
    speed_max_mps: 0.4
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [-2.4, -0.5], max: [-1.8, 0.6]}
    goal: {min: [1.8, -0.3], max: [2.4, 0.6]}
    waypoints: [[0.0, 0.0]]
    waypoint_jitter_m: 0.3
  - name: south_to_north
    count: 2
    speed_min_mps: 0.2
    speed_max_mps: 0.4
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [-0.5, -2.4], max: [0.5, -1.8]}
    goal: {min: [-0.5, 1.8], max: [0.5, 2.4]}
    waypoints: [[0.0, 0.0]]
    waypoint_jitter_m: 0.3
