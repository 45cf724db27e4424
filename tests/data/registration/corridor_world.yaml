# A straight corridor along +x with boxes (some yawed) and cylinders on both
# sides, at least 1.29 m from the centre line; no pedestrians. Used by
# tests/integration/registration_test.cpp.
name: registration_corridor
bounds: {min: [-2.0, -5.0], max: [24.0, 5.0]}
objects:
  - {type: box, name: south_a, position: [4.0, -2.0, 1.0], size: [1.5, 0.8, 2.0], texture: 1}
  - {type: box, name: north_a, position: [6.0, 2.2, 1.25], size: [1.2, 1.0, 2.5], yaw_deg: 25, texture: 2}
  - {type: cylinder, name: pillar_1, position: [8.0, -1.8, 1.5], radius: 0.3, height: 3.0, texture: 7}
  - {type: cylinder, name: post, position: [9.5, 1.7, 0.75], radius: 0.15, height: 1.5, texture: 7}
  - {type: box, name: south_b, position: [11.0, -2.2, 0.6], size: [2.0, 1.0, 1.2], yaw_deg: -20, texture: 3}
  - {type: box, name: north_b, position: [13.0, 2.3, 1.75], size: [2.5, 0.6, 3.5], texture: 4}
  - {type: cylinder, name: pillar_2, position: [15.0, -1.9, 1.25], radius: 0.4, height: 2.5, texture: 9}
  - {type: box, name: south_c, position: [17.5, -2.0, 1.5], size: [1.0, 1.0, 3.0], yaw_deg: 45, texture: 5}
  - {type: cylinder, name: pillar_3, position: [18.0, 1.9, 1.0], radius: 0.25, height: 2.0, texture: 8}
pedestrian_groups: []
