#pragma once
// The run's own bookkeeping, beside the metric definitions (metrics.hpp):
// distance flown, time hovering for lack of a path, clearances, how much of
// the time the camera saw nearby people and the flight direction, and the
// robot's counters. A measurement: it reads the world's truth and the
// robot's published state, and changes neither.

#include <array>
#include <map>
#include <set>
#include <utility>

#include <Eigen/Core>

#include "sim/loop.hpp"
#include "sim/meters/metrics.hpp"

namespace asaa::sim {

class EpisodeMeter {
 public:
  // the sampling of the measurements, on the loop's schedule (sim/schedule.hpp)
  static constexpr double kClearanceHz = 100.0;  // minimum clearances
  static constexpr double kCoverageHz = 30.0;    // camera coverage of people and of the flight direction
  static constexpr double kLeftStartM = 1.0;     // no path within this of the start, before leaving it: "at the start" (m)
  static constexpr double kNearWalkerM = 1.5;    // a walker within this (horizontal): "near a walker" (m)

  /// hfov_rad, fov_range_m: the camera's horizontal field of view and the
  /// range within which a person in it counts as seen.
  EpisodeMeter(const LoopRates& rates, double hfov_rad, double fov_range_m, const Eigen::Vector3d& p_start_W);

  // After every loop step, with the robot's state q at the step's end (its
  // truth; the episode may corrupt it for fault injection):
  /// distance and hover time, before a crash reset;
  void Progress(const ClosedLoop& loop, const QuadState& q);
  /// the robot was put back at p_W (a crash reset): that jump is not flown;
  void OnReset(const Eigen::Vector3d& p_W) { p_prev_W_ = p_W; }
  /// clearances and camera coverage, after a reset (the clearance queries
  /// are timed as collisions on `timer`).
  void Sample(const ClosedLoop& loop, const QuadState& q, core::ModuleTimer* timer);

  /// Fills distance_m, min_clearance_*, mean_speed_mps, hover_fraction,
  /// pedestrian_fov_fraction, flight_dir_fov_fraction, depth_frames,
  /// detection_frames, tracks_confirmed, timings_us and the sync warning;
  /// m->sim_time_s must be set.
  void Finish(const ClosedLoop& loop, RunMetrics* m) const;

 private:
  double dt_s_;
  double hfov_rad_, fov_range_m_;
  Ticker clearance_, coverage_;
  Eigen::Vector3d p_prev_W_;
  double distance_m_ = 0.0;
  double hover_s_ = 0.0;
  double min_static_m_, min_pedestrian_m_;
  std::map<int, std::pair<double, double>> fov_time_;  // id -> (in range, in FOV) seconds
  std::set<int> confirmed_ids_;                        // tracks the robot ever confirmed
  double flying_s_ = 0.0, flying_in_fov_s_ = 0.0;      // above 0.3 m/s, and with the velocity in the FOV
  // time without a path by reason and by place (RunMetrics::no_path_by_*)
  Eigen::Vector3d p_start_W_;
  bool left_start_ = false;  // the robot has been 1 m from the start
  std::array<double, 6> no_path_reason_s_{};
  std::array<double, 4> no_path_place_s_{};
  void SampleNoPath(const ClosedLoop& loop, const QuadState& q, double period_s);
};

}  // namespace asaa::sim
