#include "sim/meters/metrics.hpp"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include <unistd.h>

namespace asaa::sim {
namespace {

std::string Quote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

// "no value" (not finite) is null in JSON and an empty cell in CSV
std::string JsonNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : "null"; }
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
  auto str = [](const std::string& n, const std::string& v) { return Field{n, Quote(v), v, false}; };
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
      num("pedestrian_fov_fraction", m.pedestrian_fov_fraction),
      num("flight_dir_fov_fraction", m.flight_dir_fov_fraction),
      integer("depth_frames", m.depth_frames),
      integer("detection_frames", m.detection_frames),
      integer("tracks_confirmed", m.tracks_confirmed),
      num("map_precision", m.map_precision),
      num("map_recall", m.map_recall),
      integer("warnings", m.warnings),
  };
}

std::string Json(const RunMetrics& m, bool wall_clock) {
  std::ostringstream os;
  os << "{\n";
  for (const Field& f : Fields(m)) {
    if (f.wall_clock && !wall_clock) continue;
    os << "  " << Quote(f.name) << ": " << f.json << ",\n";
  }
  os << "  \"warning_messages\": [";
  for (std::size_t i = 0; i < m.warning_messages.size(); ++i) {
    os << (i ? ", " : "") << Quote(m.warning_messages[i]);
  }
  os << "],\n  \"collisions_by_cause\": {";
  for (std::size_t i = 0; i < CollisionCauses().size(); ++i) {
    const std::string& c = CollisionCauses()[i];
    os << (i ? ", " : "") << Quote(c) << ": " << Cause(m, c);
  }
  os << "}";
  if (wall_clock) {
    os << ",\n  \"timings_us\": {";
    bool first = true;
    for (const auto& [k, v] : m.timings_us) {
      os << (first ? "" : ", ") << Quote(k) << ": " << JsonNumber(v);
      first = false;
    }
    os << "}";
  }
  os << "\n}\n";
  return os.str();
}

}  // namespace

std::string CsvFixed(double v, int decimals) {
  if (!std::isfinite(v)) return "";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.*f", decimals, v);
  return buf;
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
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

std::map<std::string, std::string> ParseFlatJson(const std::string& text) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  auto skip = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  auto read_string = [&]() {
    std::string s;
    ++i;  // opening quote
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) {
        ++i;
        const char c = text[i];
        s += c == 'n' ? '\n' : c == 't' ? '\t' : c;
      } else {
        s += text[i];
      }
      ++i;
    }
    ++i;  // closing quote
    return s;
  };
  skip();
  if (i >= text.size() || text[i] != '{') throw std::runtime_error("metrics JSON: expected '{'");
  ++i;
  while (true) {
    skip();
    if (i >= text.size()) throw std::runtime_error("metrics JSON: unexpected end");
    if (text[i] == '}') break;
    if (text[i] == ',') { ++i; continue; }
    if (text[i] != '"') throw std::runtime_error("metrics JSON: expected a key");
    const std::string key = read_string();
    skip();
    if (i >= text.size() || text[i] != ':') throw std::runtime_error("metrics JSON: expected ':'");
    ++i;
    skip();
    if (text[i] == '"') {
      out[key] = read_string();
    } else if (text[i] == '[' || text[i] == '{') {
      // nested values are skipped (balanced brackets, strings respected)
      int depth = 0;
      do {
        if (text[i] == '"') { read_string(); continue; }
        if (text[i] == '[' || text[i] == '{') ++depth;
        if (text[i] == ']' || text[i] == '}') --depth;
        ++i;
      } while (i < text.size() && depth > 0);
    } else {
      const std::size_t start = i;
      while (i < text.size() && text[i] != ',' && text[i] != '}' && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      out[key] = text.substr(start, i - start);
    }
  }
  return out;
}

void WriteFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream f(tmp, std::ios::binary | std::ios::trunc);
    if (!f) throw std::runtime_error(path + ": cannot write file");
    f << content;
    f.flush();
    if (!f) throw std::runtime_error(path + ": write failed");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

}  // namespace asaa::sim
