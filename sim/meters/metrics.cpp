#include "sim/meters/metrics.hpp"

#include <cmath>
#include <cstdio>

#include "sim/io/json.hpp"

namespace asaa::sim {
namespace {

// "no value" (not finite) is null in JSON and an empty cell in CSV
std::string CsvNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : ""; }

struct Field {
  std::string name;
  std::string json;  // JSON text of the value
  std::string csv;   // CSV text of the value
  bool wall_clock = false;
};

int Cause(const RunMetrics& m, const std::string& cause) { return m.CollisionsByCause(cause); }

std::vector<Field> Fields(const RunMetrics& m) {
  auto num = [](const std::string& n, double v, bool wall = false) {
    return Field{n, JsonNumber(v), CsvNumber(v), wall};
  };
  auto integer = [](const std::string& n, long long v) {
    return Field{n, std::to_string(v), std::to_string(v), false};
  };
  auto str = [](const std::string& n, const std::string& v) { return Field{n, JsonQuote(v), v, false}; };
  return {
      str("scenario", m.scenario),
      str("paradigm", m.paradigm),
      Field{"seed", std::to_string(m.seed), std::to_string(m.seed), false},
      str("version", m.version),
      str("config_hash", m.config_hash),
      str("status", m.status),
      str("failure_reason", m.failure_reason),
      num("sim_time_s", m.sim_time_s),
      num("wall_time_s", m.wall_time_s, true),
      num("real_time_factor", m.real_time_factor, true),
      integer("collisions", m.collisions),
      integer("collisions_moving", m.collisions_moving),
      integer("collisions_static", m.collisions_static),
      integer("collisions_pedestrian", m.collisions_pedestrian),
      integer("crashes", m.crashes),
      integer("contact_episodes", m.contact_episodes),
      integer("collisions_hover", Cause(m, "hover")),
      integer("collisions_unseen_static", Cause(m, "unseen_static")),
      integer("collisions_mapped_static", Cause(m, "mapped_static")),
      integer("collisions_untracked_pedestrian", Cause(m, "untracked_pedestrian")),
      integer("collisions_tracked_pedestrian", Cause(m, "tracked_pedestrian")),
      num("min_clearance_static_m", m.min_clearance_static_m),
      num("min_clearance_pedestrian_m", m.min_clearance_pedestrian_m),
      num("mean_speed_mps", m.mean_speed_mps),
      num("distance_m", m.distance_m),
      integer("goals_reached", m.goals_reached),
      integer("goal_changes", m.goal_changes),
      num("hover_fraction", m.hover_fraction),
      num("no_path_static_fraction", m.no_path_by_reason[0]),
      num("no_path_dynamic_fraction", m.no_path_by_reason[1]),
      num("no_path_outside_fraction", m.no_path_by_reason[2]),
      num("no_path_infeasible_fraction", m.no_path_by_reason[3]),
      num("no_path_altitude_fraction", m.no_path_by_reason[4]),
      num("no_path_unseen_fraction", m.no_path_by_reason[5]),
      num("no_path_at_start_fraction", m.no_path_by_place[0]),
      num("no_path_near_static_fraction", m.no_path_by_place[1]),
      num("no_path_near_walker_fraction", m.no_path_by_place[2]),
      num("no_path_elsewhere_fraction", m.no_path_by_place[3]),
      num("pedestrian_fov_fraction", m.pedestrian_fov_fraction),
      num("flight_dir_fov_fraction", m.flight_dir_fov_fraction),
      integer("depth_frames", m.depth_frames),
      integer("detection_frames", m.detection_frames),
      integer("tracks_confirmed", m.tracks_confirmed),
      num("map_precision", m.map_precision),
      num("map_recall", m.map_recall),
      num("map_false_pedestrian", m.map_false_pedestrian),
      num("map_false_near_static", m.map_false_near_static),
      num("map_false_floating", m.map_false_floating),
      integer("warnings", m.warnings),
  };
}

std::string Json(const RunMetrics& m, bool wall_clock) {
  JsonObject o;
  for (const Field& f : Fields(m)) {
    if (f.wall_clock && !wall_clock) continue;
    o.Raw(f.name, f.json);
  }
  std::vector<std::string> messages;
  for (const std::string& w : m.warning_messages) messages.push_back(JsonQuote(w));
  o.Raw("warning_messages", JsonInlineList(messages));
  JsonObject causes;
  for (const std::string& c : CollisionCauses()) causes.Integer(c, Cause(m, c));
  o.Raw("collisions_by_cause", causes.Inline());
  if (wall_clock) {
    JsonObject timings;
    for (const auto& [k, v] : m.timings_us) timings.Number(k, v);
    o.Raw("timings_us", timings.Inline());
  }
  return o.Lines();
}

}  // namespace

std::string CsvFixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

const std::vector<std::string>& CollisionCauses() {
  static const std::vector<std::string> causes = {"hover", "unseen_static", "mapped_static",
                                                  "untracked_pedestrian", "tracked_pedestrian"};
  return causes;
}

std::string CollisionsCsv(const std::vector<CollisionRecord>& records) {
  static const char* kReasons[] = {"ok", "static", "dynamic", "outside", "infeasible", "altitude", "unseen"};
  std::string out =
      "t_s,kind,object,cause,counted,crash,contact_episodes,relative_speed_mps,robot_speed_mps,hovering,"
      "had_path,flight_dir_in_fov,object_in_fov_1s,map_distance_m,true_clearance_m,surface_in_map,"
      "tracked,robot_closing_mps,object_closing_mps,no_path_last_1s";
  for (int r = 1; r < 7; ++r) out += std::string(",rejected_") + kReasons[r];
  out += "\n";
  auto b = [](bool v) { return std::string(v ? "1" : "0"); };
  auto f = [](double v) { return CsvFixed(v, 3); };
  for (const CollisionRecord& c : records) {
    out += f(c.t_s) + "," + c.kind + "," + c.object + "," + c.cause + "," + b(c.counted) + "," +
           b(c.crash) + "," + std::to_string(c.contact_episodes) + "," + f(c.relative_speed_mps) +
           "," + f(c.robot_speed_mps) + "," + b(c.hovering) + "," + b(c.had_path) + "," +
           std::to_string(c.flight_dir_in_fov) + "," + b(c.object_in_fov_1s) + "," +
           f(c.map_distance_m) + "," + f(c.true_clearance_m) + "," +
           std::to_string(c.surface_in_map) + "," + std::to_string(c.tracked) + "," +
           f(c.robot_closing_mps) + "," + f(c.object_closing_mps) + "," +
           b(c.no_path_last_1s);
    for (int r = 1; r < 7; ++r)
      out += "," + f(r < static_cast<int>(c.rejected_share.size()) ? c.rejected_share[r] : 0.0);
    out += "\n";
  }
  return out;
}

std::string RunMetrics::ToJson() const { return Json(*this, true); }

std::string RunMetrics::ToJsonWithoutWallClock() const { return Json(*this, false); }

int RunMetrics::CollisionsByCause(const std::string& cause) const {
  const auto it = collisions_by_cause.find(cause);
  return it == collisions_by_cause.end() ? 0 : it->second;
}

void RunMetrics::Warn(const std::string& message) {
  ++warnings;
  if (warning_messages.size() < 20) warning_messages.push_back(message);
}

const std::vector<std::string>& MetricColumns() {
  static const std::vector<std::string> columns = [] {
    std::vector<std::string> c;
    for (const Field& f : Fields(RunMetrics{})) c.push_back(f.name);
    return c;
  }();
  return columns;
}

std::vector<std::string> MetricRow(const RunMetrics& m) {
  std::vector<std::string> row;
  for (const Field& f : Fields(m)) row.push_back(f.csv);
  return row;
}

}  // namespace asaa::sim
