# The owl-and-rat arena (paper Sec. V-A): 6 m x 6 m (inner faces at x, y = -3
# and +3, 36 m^2), walls, two pillars, two boxes, and 4 walkers (0.11 people
# per m^2) at the paper's pedestrian speeds (0.5-1.5 m/s; the paper gives
# speeds for the street only). Each walker crosses from a random point near
# one side to a random point near the opposite side (one walker per side), so
# the paths cross all over the arena instead of all through its centre; on
# arrival a walker starts again from its own side.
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
    count: 1
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [-2.7, -2.6], max: [-2.4, 2.6]}
    goal: {min: [2.4, -2.6], max: [2.7, 2.6]}
  - name: east_to_west
    count: 1
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [2.4, -2.6], max: [2.7, 2.6]}
    goal: {min: [-2.7, -2.6], max: [-2.4, 2.6]}
  - name: south_to_north
    count: 1
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [-2.6, -2.7], max: [2.6, -2.4]}
    goal: {min: [-2.6, 2.4], max: [2.6, 2.7]}
  - name: north_to_south
    count: 1
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.7
    spawn: {min: [-2.6, 2.4], max: [2.6, 2.7]}
    goal: {min: [-2.6, -2.7], max: [2.6, -2.4]}
