#pragma once
// Collision encounters of one run with their circumstances and a cause each
// (results/README.md "Collisions and their causes"), and the map's quality
// against the truth. A measurement: it reads the world's truth and the
// robot's published state, and changes neither.

#include <array>
#include <deque>
#include <map>
#include <vector>

#include <Eigen/Core>

#include "core/pipeline.hpp"  // the map and the plan types, through the public interface
#include "sim/loop.hpp"
#include "sim/meters/metrics.hpp"

namespace asaa::sim {

class EncounterMeter {
 public:
  /// hfov_rad: the camera's horizontal field of view; fov_range_m: the range
  /// within which an object in the FOV counts as in view.
  EncounterMeter(const WorldConfig& world, double hfov_rad, double fov_range_m);

  /// Called after every physics step with that step's collision events (before
  /// a crash reset). `events` are the contact episodes World released.
  void OnStep(const ClosedLoop& loop, const std::vector<CollisionEvent>& events);

  /// Fills collisions, collisions_moving, collisions_static,
  /// collisions_pedestrian, collisions_by_cause, contact_episodes, crashes,
  /// collision_records, map_precision and map_recall.
  void Finish(RunMetrics* m) const;

  /// True when a collision encounter began (counted) among this step's events.
  [[nodiscard]] bool CollisionNow() const { return collision_now_; }
  /// True when a crash happened in this step's events.
  [[nodiscard]] bool CrashNow() const { return crash_now_; }
  /// The collision encounters so far (crashes included): the rows of collisions.csv.
  [[nodiscard]] const std::vector<CollisionRecord>& Records() const { return records_; }

 private:
  // the robot and its surroundings at one moment, at 20 Hz
  struct Snapshot {
    double t_s = 0.0;
    Eigen::Vector3d p_W = Eigen::Vector3d::Zero();
    Eigen::Vector3d v_W = Eigen::Vector3d::Zero();
    double camera_yaw_W = 0.0;
    bool has_path = false;
    double map_distance_m = -1.0;
    double clearance_static_m = 0.0;
    std::vector<Eigen::Vector3d> tracks_W;               // confirmed track centres
    std::map<int, Eigen::Vector4d> peds;                 // id -> (x, y, vx, vy) within reach
    std::array<int, core::kNumPlanReasons> rejected{};   // of the last planning cycle
  };
  struct OccupancyAt {
    double t_s = 0.0;
    core::OccupancyBits bits;
  };

  void TakeSnapshot(const ClosedLoop& loop);
  void Begin(const ClosedLoop& loop, const CollisionEvent& e);
  [[nodiscard]] const Snapshot& SnapshotAt(double t_s) const;
  [[nodiscard]] bool HadPathAt(double t_s) const;
  [[nodiscard]] bool InFov(const Snapshot& s, const Eigen::Vector2d& p_W) const;

  const WorldConfig& world_;
  double hfov_rad_ = 0.0;
  double fov_range_m_ = 0.0;
  // the sampling, on the loop's schedule (set at the first step): snapshots
  // at 20 Hz, occupancy at 10 Hz, map quality at 1 Hz
  bool started_ = false;
  Ticker snapshot_tick_, occupancy_tick_, quality_tick_;
  std::deque<Snapshot> history_;          // the last 1.5 s
  std::deque<OccupancyAt> occupancy_;     // the last 0.8 s at 10 Hz
  // every walker's body (x, y, radius, height) at 10 Hz over the last 2 s: the
  // map's false occupied voxels in a body or its recent path
  std::deque<std::pair<double, std::vector<Eigen::Vector4d>>> walkers_;
  static constexpr double kWalkerPathS = 2.0;
  [[nodiscard]] bool InWalkerPath(const Eigen::Vector3d& c_W, double margin_m) const;
  double false_pedestrian_sum_ = 0.0, false_near_static_sum_ = 0.0, false_floating_sum_ = 0.0;
  std::vector<std::pair<double, bool>> path_changes_;  // (time, has_path) at each change
  std::map<int, size_t> open_;            // encounter id -> index into records_
  std::vector<CollisionRecord> records_;
  int contact_episodes_ = 0, crashes_ = 0;
  bool collision_now_ = false, crash_now_ = false;
  double precision_sum_ = 0.0, recall_sum_ = 0.0;
  int precision_n_ = 0, recall_n_ = 0;
};

}  // namespace asaa::sim
