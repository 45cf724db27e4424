#pragma once
// The inspectable state of the simulated world (truth). Read by metrics,
// the renderer, sensors and videos; never by core/.

#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace asaa::sim {

/// The quadrotor and its head, as the physics has them.
struct QuadState {
  Eigen::Vector3d p_WB = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q_WB = Eigen::Quaterniond::Identity();
  Eigen::Vector3d v_WB = Eigen::Vector3d::Zero();   // (m/s)
  Eigen::Vector3d w_B = Eigen::Vector3d::Zero();    // body rates (rad/s)
  double head_angle_rad = 0.0;                      // hinge angle, H relative to B
  double head_rate_rad_s = 0.0;                     // hinge rate
  Eigen::Quaterniond q_WH = Eigen::Quaterniond::Identity();  // head orientation in W
  Eigen::Vector3d p_WH = Eigen::Vector3d::Zero();   // head body origin in W (m)
  Eigen::Vector3d w_WH = Eigen::Vector3d::Zero();   // head angular velocity in W (rad/s)
  std::array<double, 4> rotor_omega_rad_s{0.0, 0.0, 0.0, 0.0};
};

/// One pedestrian: a vertical cylinder standing on the ground.
struct PedestrianState {
  int id = 0;                                      // stable while alive; new on respawn
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();   // ground position of the body axis (m)
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();   // (m/s)
  double radius_m = 0.25;
  double height_m = 1.75;
  double gait_phase = 0.0;                         // walking cycle phase (rad), for rendering
};

}  // namespace asaa::sim
