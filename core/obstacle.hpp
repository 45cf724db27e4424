#pragma once
// What the tracker tells the planner about one dynamic obstacle.

#include <Eigen/Core>

namespace asaa::core {

/// A tracked obstacle as a cylinder whose centre moves at constant velocity.
/// At a future time t (s, from `stamp_s`) the centre is p_W + v_W t and its
/// covariance is P_W + 0.25 t^4 diag(accel_var) (eq:Sigma, plus the current
/// estimate's covariance; see FIDELITY.md row 9).
struct ObstaclePrediction {
  int id = -1;
  double stamp_s = 0.0;                              // time of p_W, v_W (s)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // cylinder centre (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();     // velocity (m/s)
  Eigen::Matrix3d P_W = Eigen::Matrix3d::Identity(); // position covariance (m^2)
  Eigen::Vector3d accel_var = Eigen::Vector3d::Constant(1.5 * 1.5);  // (m/s^2)^2
  double radius_m = 0.3;
  double height_m = 1.75;
  double last_seen_s = 0.0;                          // time of the last associated detection

  /// Centre at absolute time t.
  [[nodiscard]] Eigen::Vector3d CentreAt(double t) const { return p_W + v_W * (t - stamp_s); }
  /// Position covariance at absolute time t (eq:Sigma plus the current covariance).
  [[nodiscard]] Eigen::Matrix3d CovarianceAt(double t) const {
    const double dt = t - stamp_s;
    return P_W + Eigen::Matrix3d(0.25 * dt * dt * dt * dt * accel_var.asDiagonal());
  }
};

}  // namespace asaa::core
