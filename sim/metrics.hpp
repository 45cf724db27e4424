#pragma once
// The metrics of one run, defined in this one place (documented in
// results/README.md), their JSON form (metrics.json) and their CSV columns
// (summary.csv).

#include <cstdint>
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace asaa::sim {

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
  int collisions = 0;              // contact episodes that were not severe
  int collisions_moving = 0;       // of those, while the planner had a path
  int collisions_static = 0;       // of collisions: with static geometry or the ground
  int collisions_pedestrian = 0;   // of collisions: with a pedestrian
  int crashes = 0;                 // severe contact episodes (robot reset, run goes on)
  double min_clearance_static_m = std::numeric_limits<double>::infinity();
  double min_clearance_pedestrian_m = std::numeric_limits<double>::infinity();
  // progress
  double mean_speed_mps = 0.0;     // distance / sim time
  double distance_m = 0.0;
  int goals_reached = 0;
  int goal_changes = 0;
  double hover_fraction = 0.0;     // time hovering for lack of a path / sim time
  // perception
  double pedestrian_fov_fraction = 0.0;  // mean over pedestrians within range of the time in the FOV
  double flight_dir_fov_fraction = 0.0;  // share of the time flying (> 0.3 m/s) with the velocity in the FOV
  int depth_frames = 0;
  int detection_frames = 0;
  int tracks_confirmed = 0;        // tracks ever confirmed
  // health
  int warnings = 0;
  std::vector<std::string> warning_messages;  // the first few
  std::map<std::string, double> timings_us;   // mean compute time per call, per module

  /// The JSON text of metrics.json (keys as DESIGN lists them, plus more).
  [[nodiscard]] std::string ToJson() const;
  /// The same without wall-clock fields, for reproducibility checks.
  [[nodiscard]] std::string ToJsonWithoutWallClock() const;
  void Warn(const std::string& message);
};

/// Columns of summary.csv (metric names, identical to the JSON keys).
const std::vector<std::string>& MetricColumns();
/// Values of one run in the order of MetricColumns().
std::vector<std::string> MetricRow(const RunMetrics& m);
/// Parses metrics.json written by ToJson (flat scalar keys only) into name -> text value.
std::map<std::string, std::string> ParseFlatJson(const std::string& text);

/// Shortest decimal text that reads back to the same double ("inf", "nan" as strings).
std::string FormatDouble(double v);

/// Writes `content` to `path` through a temporary file and a rename, so a
/// killed process never leaves a half-written file.
void WriteFileAtomic(const std::string& path, const std::string& content);

}  // namespace asaa::sim
