# A 50 m pedestrian street along +x (paper Sec. V-A): shop fronts on both sides
# (inner faces at y = -4 and +4), poles, benches, trees and planters; two
# pedestrian groups walking both ways at 0.5-1.5 m/s, 30 people at density 1.
# The first and last 3 m of the middle lane (|y| < 2) are free of static objects.
name: street
bounds: {min: [-5.0, -7.0], max: [55.0, 7.0]}
ground_color: [0.42, 0.42, 0.40]
sky_color: [0.70, 0.80, 0.95]
light_direction: [-0.3, -0.2, -1.0]
density_scale: 1.0
objects:
  # shop fronts: 10 m segments, 0.5 m thick
  - {type: box, name: shop_south_0, position: [5.0, -4.25, 3.00], size: [10.0, 0.5, 6.0], color: [0.78, 0.52, 0.4], texture: 1}
  - {type: box, name: shop_south_1, position: [15.0, -4.25, 2.25], size: [10.0, 0.5, 4.5], color: [0.7, 0.7, 0.62], texture: 2}
  - {type: box, name: shop_south_2, position: [25.0, -4.25, 3.75], size: [10.0, 0.5, 7.5], color: [0.55, 0.62, 0.72], texture: 3}
  - {type: box, name: shop_south_3, position: [35.0, -4.25, 2.50], size: [10.0, 0.5, 5.0], color: [0.8, 0.74, 0.55], texture: 4}
  - {type: box, name: shop_south_4, position: [45.0, -4.25, 3.25], size: [10.0, 0.5, 6.5], color: [0.62, 0.5, 0.6], texture: 5}
  - {type: box, name: shop_north_0, position: [5.0, 4.25, 3.75], size: [10.0, 0.5, 7.5], color: [0.55, 0.62, 0.72], texture: 1}
  - {type: box, name: shop_north_1, position: [15.0, 4.25, 2.50], size: [10.0, 0.5, 5.0], color: [0.8, 0.74, 0.55], texture: 2}
  - {type: box, name: shop_north_2, position: [25.0, 4.25, 3.25], size: [10.0, 0.5, 6.5], color: [0.62, 0.5, 0.6], texture: 3}
  - {type: box, name: shop_north_3, position: [35.0, 4.25, 3.00], size: [10.0, 0.5, 6.0], color: [0.78, 0.52, 0.4], texture: 4}
  - {type: box, name: shop_north_4, position: [45.0, 4.25, 2.25], size: [10.0, 0.5, 4.5], color: [0.7, 0.7, 0.62], texture: 5}
  # street lamps / poles
  - {type: cylinder, name: pole, position: [6.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [6.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [14.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [14.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [22.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [22.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [30.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [30.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [38.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [38.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [46.0, -3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  - {type: cylinder, name: pole, position: [46.0, 3.4, 1.75], radius: 0.06, height: 3.5, color: [0.25, 0.25, 0.28]}
  # benches
  - {type: box, name: bench, position: [10.0, -3.45, 0.225], size: [1.6, 0.5, 0.45], color: [0.45, 0.30, 0.18], texture: 6}
  - {type: box, name: bench, position: [26.0, 3.45, 0.225], size: [1.6, 0.5, 0.45], color: [0.45, 0.30, 0.18], texture: 6}
  - {type: box, name: bench, position: [34.0, -3.45, 0.225], size: [1.6, 0.5, 0.45], color: [0.45, 0.30, 0.18], texture: 6}
  - {type: box, name: bench, position: [42.0, 3.45, 0.225], size: [1.6, 0.5, 0.45], color: [0.45, 0.30, 0.18], texture: 6}
  # trees: trunk and crown (the crown is above head height)
  - {type: cylinder, name: tree_trunk, position: [9.0, 3.0, 1.25], radius: 0.15, height: 2.5, color: [0.40, 0.28, 0.18], texture: 7}
  - {type: cylinder, name: tree_crown, position: [9.0, 3.0, 3.25], radius: 0.8, height: 1.5, color: [0.25, 0.50, 0.22], texture: 8}
  - {type: cylinder, name: tree_trunk, position: [18.0, -3.0, 1.25], radius: 0.15, height: 2.5, color: [0.40, 0.28, 0.18], texture: 7}
  - {type: cylinder, name: tree_crown, position: [18.0, -3.0, 3.25], radius: 0.8, height: 1.5, color: [0.25, 0.50, 0.22], texture: 8}
  - {type: cylinder, name: tree_trunk, position: [27.0, -3.0, 1.25], radius: 0.15, height: 2.5, color: [0.40, 0.28, 0.18], texture: 7}
  - {type: cylinder, name: tree_crown, position: [27.0, -3.0, 3.25], radius: 0.8, height: 1.5, color: [0.25, 0.50, 0.22], texture: 8}
  - {type: cylinder, name: tree_trunk, position: [36.0, 3.0, 1.25], radius: 0.15, height: 2.5, color: [0.40, 0.28, 0.18], texture: 7}
  - {type: cylinder, name: tree_crown, position: [36.0, 3.0, 3.25], radius: 0.8, height: 1.5, color: [0.25, 0.50, 0.22], texture: 8}
  - {type: cylinder, name: tree_trunk, position: [44.0, -3.0, 1.25], radius: 0.15, height: 2.5, color: [0.40, 0.28, 0.18], texture: 7}
  - {type: cylinder, name: tree_crown, position: [44.0, -3.0, 3.25], radius: 0.8, height: 1.5, color: [0.25, 0.50, 0.22], texture: 8}
  # planters in the middle of the street
  - {type: cylinder, name: planter, position: [16.0, 0.4, 0.4], radius: 0.45, height: 0.8, color: [0.50, 0.48, 0.45], texture: 9}
  - {type: cylinder, name: planter, position: [31.0, -0.5, 0.4], radius: 0.45, height: 0.8, color: [0.50, 0.48, 0.45], texture: 9}
  - {type: cylinder, name: planter, position: [40.0, 1.0, 0.4], radius: 0.45, height: 0.8, color: [0.50, 0.48, 0.45], texture: 9}
pedestrian_groups:
  - name: eastbound
    count: 15
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.75
    spawn: {min: [0.3, -3.2], max: [2.5, 3.2]}
    goal: {min: [47.5, -3.5], max: [50.0, 3.5]}
    waypoints: [[12.5, -1.5], [25.0, -1.0], [37.5, -1.5]]
    waypoint_jitter_m: 1.5
  - name: westbound
    count: 15
    speed_min_mps: 0.5
    speed_max_mps: 1.5
    radius_m: 0.25
    height_m: 1.75
    spawn: {min: [47.5, -3.2], max: [49.7, 3.2]}
    goal: {min: [0.0, -3.5], max: [2.5, 3.5]}
    waypoints: [[37.5, 1.5], [25.0, 1.0], [12.5, 1.5]]
    waypoint_jitter_m: 1.5
