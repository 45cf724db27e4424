#pragma once
// The metrics of one run, defined in this one place (documented in
// results/README.md), their JSON form (metrics.json) and their CSV columns
// (summary.csv).

#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/units.hpp"

namespace asaa::sim {

/// The causes a collision encounter is given (results/README.md, "Collisions and their causes").
const std::vector<std::string>& CollisionCauses();

/// One collision encounter and its circumstances: a row of collisions.csv.
/// "Before" is t_s - 0.5 s; NaN or -1 where a field does not apply.
struct CollisionRecord {
  double t_s = 0.0;                 // first contact (s)
  std::string kind;                 // "static", "pedestrian", "ground"
  std::string object;               // object name, "pedestrian <id>" or "ground"
  int contact_episodes = 0;         // contact episodes in the encounter
  bool counted = false;             // counted in `collisions` (its first contact was not a crash)
  bool crash = false;               // a crash happened in the encounter
  double relative_speed_mps = 0.0;  // max approach speed along the contact normal (m/s)
  double robot_speed_mps = 0.0;     // at first contact (m/s)
  bool hovering = false;            // the planner had no path at first contact
  bool had_path = false;            // the planner had a path at first contact
  int flight_dir_in_fov = -1;       // velocity direction inside the camera's FOV before; -1: not flying
  bool object_in_fov_1s = false;    // the object inside the camera's FOV at some time in the last 1 s
  double map_distance_m = 0.0;      // the robot's map distance at its position before (m; -1 outside)
  double true_clearance_m = 0.0;    // true clearance before: static (static kinds) or to the person (m)
  int surface_in_map = -1;          // static: an occupied voxel within one voxel of the contact point before
  int tracked = -1;                 // pedestrian: a confirmed track within 0.5 m of the person before
  double robot_closing_mps = 0.0;   // robot velocity along the line to the object, before (m/s)
  double object_closing_mps = 0.0;  // object velocity along the line to the robot, before (m/s)
  bool no_path_last_1s = false;     // some planning cycle of the last 1 s found no path
  std::vector<double> rejected_share;  // (kNumPlanReasons) candidates rejected per reason in those cycles
  std::string cause;                // one of CollisionCauses()
};

/// The text of collisions.csv (a header line, one row per encounter).
std::string CollisionsCsv(const std::vector<CollisionRecord>& records);

struct RunMetrics {
  // identity
  std::string scenario;
  std::string paradigm;
  std::uint64_t seed = 0;
  std::string version;
  std::string config_hash;
  std::string status = "ok";       // "ok", "timeout" (street goal not reached), "failed"
  std::string failure_reason;
  // time
  double sim_time_s = 0.0;
  double wall_time_s = 0.0;
  double real_time_factor = 0.0;   // sim time / wall time
  // safety
  int collisions = 0;              // encounters (first contact to encounter_gap_s out of
                                   // contact with that thing) that did not begin as a crash
  int collisions_moving = 0;       // of those, begun while the planner had a path
  int collisions_static = 0;       // of collisions: with static geometry or the ground
  int collisions_pedestrian = 0;   // of collisions: with a pedestrian
  std::map<std::string, int> collisions_by_cause;  // of collisions, per CollisionCauses()
  int contact_episodes = 0;        // contact episodes that were not severe (the old count)
  int crashes = 0;                 // severe contact episodes (robot reset, run goes on)
  double min_clearance_static_m = std::numeric_limits<double>::infinity();
  double min_clearance_pedestrian_m = std::numeric_limits<double>::infinity();
  // progress
  double mean_speed_mps = 0.0;     // distance / sim time
  double distance_m = 0.0;
  int goals_reached = 0;
  int goal_changes = 0;
  double hover_fraction = 0.0;     // time hovering for lack of a path / sim time
  // the time without a path (at 100 Hz) / sim time, split by the most frequent
  // rejection reason of the last planning call (static, dynamic, outside,
  // infeasible, altitude, unseen: PlanReason 1..6), and by where the robot
  // was (the first that holds): at the start (not yet 1 m from it), within
  // D_min of a static object (centre distance), within 1.5 m of a walker
  // (horizontal centre distance), elsewhere
  std::array<double, 6> no_path_by_reason{};
  std::array<double, 4> no_path_by_place{};
  // perception
  double pedestrian_fov_fraction = 0.0;  // mean over pedestrians within range of the time in the FOV
  double flight_dir_fov_fraction = 0.0;  // share of the time flying (> 0.3 m/s) with the velocity in the FOV
  int depth_frames = 0;
  int detection_frames = 0;
  int tracks_confirmed = 0;        // tracks ever confirmed
  double map_precision = 0.0;      // mean at 1 Hz: occupied voxels within one voxel of static geometry
  double map_recall = 0.0;         // mean at 1 Hz: seen object-surface voxels within 2 m that are occupied
  // mean at 1 Hz of the shares of the occupied voxels that are false (beyond
  // one voxel of static geometry), by what they are: within a walker's body
  // or the path it walked in the last 2 s; near static geometry (within
  // 0.36 m, three voxels); floating in free space. With map_precision they sum to 1.
  double map_false_pedestrian = 0.0;
  double map_false_near_static = 0.0;
  double map_false_floating = 0.0;
  std::vector<CollisionRecord> collision_records;  // collisions.csv
  // health
  int warnings = 0;
  std::vector<std::string> warning_messages;  // the first few
  std::map<std::string, double> timings_us;   // mean compute time per call, per module

  /// The JSON text of metrics.json (keys: results/README.md "Metrics").
  [[nodiscard]] std::string ToJson() const;
  /// The same without wall-clock fields, for reproducibility checks.
  [[nodiscard]] std::string ToJsonWithoutWallClock() const;
  void Warn(const std::string& message);
  /// collisions_by_cause[cause], 0 when absent.
  [[nodiscard]] int CollisionsByCause(const std::string& cause) const;
};

/// True when direction d_W (horizontal, from the camera) lies within half the
/// horizontal FOV of the camera's world yaw: the meters' one test of "in view".
inline bool InHorizontalFov(const Eigen::Vector2d& d_W, double camera_yaw_W, double hfov_rad) {
  return std::abs(core::AngleDiff(std::atan2(d_W.y(), d_W.x()), camera_yaw_W)) <= 0.5 * hfov_rad;
}

/// Columns of summary.csv (metric names, identical to the JSON keys).
const std::vector<std::string>& MetricColumns();
/// Values of one run in the order of MetricColumns().
std::vector<std::string> MetricRow(const RunMetrics& m);
/// metrics.json is read back with ParseFlatJson (sim/io/json.hpp).
/// A CSV cell with `decimals` places; empty for "no value" (not finite, e.g.
/// the clearance to pedestrians in a world without any). JSON writes null.
std::string CsvFixed(double v, int decimals);

}  // namespace asaa::sim
