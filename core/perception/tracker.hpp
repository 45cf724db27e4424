#pragma once
// World-frame multi-object tracker: SORT modified as in the paper (Sec. III-D).
// One constant-velocity Kalman filter per axis, association by the Hungarian
// method on the gated squared Mahalanobis distance.

#include <vector>

#include <Eigen/Core>

#include "core/perception/detection_lifting.hpp"
#include "core/obstacle.hpp"
#include "core/serialize.hpp"

namespace asaa::core {

struct TrackerParams {
  double accel_sigma_mps2 = 1.5;    // acceleration sigma of a person, eq:prediction (m/s^2)
  double meas_sigma_m = 0.15;       // position measurement sigma per axis (m)
  double init_vel_sigma_mps = 1.5;  // velocity sigma of a new track per axis (m/s)
  double gate_chi2 = 11.34;         // gate on the squared Mahalanobis distance (3 dof, 99%) (-)
  // second pass between the tracks and detections left over by the first: a
  // wider gate (3 dof, 99.99%) so that a 1-in-100 noisy detection updates its
  // track instead of spawning a duplicate; 0 disables the pass
  double second_gate_chi2 = 21.1;
  int confirm_hits = 2;             // associated detections before a track is confirmed (-)
  double tentative_timeout_s = 0.5; // a tentative track unseen this long is deleted (s)
  double predict_timeout_s = 2.0;   // not given to the planner after this long unseen, Sec. V-B (s)
  double delete_after_s = 5.0;      // deleted after this long unseen (s)
  double max_speed_mps = 3.0;       // a track estimated faster is not given to the planner (m/s)
  // two tracks whose centres are closer than this (horizontally) describe one
  // person (two bodies cannot overlap so far): the one seen last is kept. A
  // detection lifted off the person (depth from an occluder or the background)
  // otherwise seeds a duplicate that coasts for predict_timeout_s; 0: off (m)
  double merge_distance_m = 0.3;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("accel_sigma_mps2", &accel_sigma_mps2, Check().NonNegative());
    a->Visit("meas_sigma_m", &meas_sigma_m, Check().Positive());
    a->Visit("init_vel_sigma_mps", &init_vel_sigma_mps, Check().Positive());
    a->Visit("gate_chi2", &gate_chi2, Check().Positive());
    a->Visit("second_gate_chi2", &second_gate_chi2, Check().NonNegative());
    a->Visit("confirm_hits", &confirm_hits, Check().AtLeast(1));
    a->Visit("tentative_timeout_s", &tentative_timeout_s, Check().Positive());
    a->Visit("predict_timeout_s", &predict_timeout_s, Check().Positive());
    a->Visit("delete_after_s", &delete_after_s, Check().Positive());
    a->Visit("max_speed_mps", &max_speed_mps, Check().Positive());
    a->Visit("merge_distance_m", &merge_distance_m, Check().NonNegative());
  }
};

struct Track {
  int id = -1;
  bool confirmed = false;
  int hits = 0;               // associated detections so far
  double last_update_s = 0.0; // time x, P refer to (s)
  double last_seen_s = 0.0;   // time of the last associated detection (s)
  Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();  // [px, vx, py, vy, pz, vz]
  Eigen::Matrix<double, 6, 6> P = Eigen::Matrix<double, 6, 6>::Identity();
  double radius_m = 0.0;      // running mean of the detections (m)
  double height_m = 0.0;      // running mean of the detections (m)

  [[nodiscard]] Eigen::Vector3d Position() const { return {x(0), x(2), x(4)}; }
  [[nodiscard]] Eigen::Vector3d Velocity() const { return {x(1), x(3), x(5)}; }
  [[nodiscard]] Eigen::Matrix3d PositionCovariance() const;
};

class Tracker {
 public:
  explicit Tracker(const TrackerParams& params);
  /// Predict all tracks to t, associate, update, spawn, delete. Detections older
  /// than a track's last update are applied without going back in time (dt = 0).
  void Update(double t, const std::vector<LiftedObstacle>& detections);
  /// Confirmed tracks seen within predict_timeout_s of t_now.
  [[nodiscard]] std::vector<ObstaclePrediction> Predictions(double t_now) const;
  [[nodiscard]] const std::vector<Track>& Tracks() const { return tracks_; }
  [[nodiscard]] const TrackerParams& params() const { return params_; }

 private:
  void Predict(Track* tr, double t) const;
  TrackerParams params_;
  std::vector<Track> tracks_;
  int next_id_ = 0;
};

}  // namespace asaa::core
