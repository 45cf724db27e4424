#include "tools/bench/scaling.hpp"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <ostream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/bench/bench.hpp"

#ifndef ASAA_SOURCE_DIR
#define ASAA_SOURCE_DIR ""
#endif

namespace asaa::tools {
namespace {

std::vector<std::string> SplitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

int ParseInt(const std::string& flag, const std::string& text) {
  size_t used = 0;
  int v = 0;
  try {
    v = std::stoi(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || v < 0) throw OptionError(flag, "expected integers >= 0, got \"" + text + "\"");
  return v;
}

std::string ScalingTable(const std::vector<ScalingPoint>& points) {
  std::string out = "axis         value      total";
  char cell[64];
  for (int i = 0; i < core::kModules; ++i) {
    std::snprintf(cell, sizeof(cell), " %11s", core::ModuleName(static_cast<core::Module>(i)));
    out += cell;
  }
  out += "\n";
  for (const ScalingPoint& p : points) {
    std::snprintf(cell, sizeof(cell), "%-12s %-9s %7.1f", p.axis.c_str(), p.value.c_str(), 1e3 * p.cpu.cpu_s / p.sim_s);
    out += cell;
    for (double s : p.cpu.module_cpu_s) {
      std::snprintf(cell, sizeof(cell), " %11.1f", 1e3 * s / p.sim_s);
      out += cell;
    }
    out += "\n";
  }
  return out;
}

std::string ScalingJson(const ScalingRequest& r, const std::vector<ScalingPoint>& points, double load) {
  std::vector<std::string> modules, rows;
  for (int i = 0; i < core::kModules; ++i)
    modules.push_back(sim::JsonQuote(core::ModuleName(static_cast<core::Module>(i))));
  for (const ScalingPoint& p : points) {
    rows.push_back(sim::JsonObject()
                       .String("axis", p.axis)
                       .String("value", p.value)
                       .Integer("pedestrians", p.pedestrians)
                       .Integer("width", p.width)
                       .Integer("height", p.height)
                       .Integer("map_voxels_per_axis", p.map_voxels)
                       .Number("sim_s", p.sim_s)
                       .Number("wall_ms_per_s", 1e3 * p.cpu.wall_s / p.sim_s)
                       .Raw("cpu_ms_per_s", LoopSplitJson(p.cpu, p.sim_s))
                       .Inline());
  }
  return sim::JsonObject()
      .String("scenario", r.scenario)
      .String("paradigm", "asaa")
      .Integer("seed", 1)
      .Number("sim_seconds", r.seconds)
      .Integer("reps", r.reps)
      .Number("load_average", load)
      .String("unit", "CPU ms per simulated second")
      .Raw("modules", sim::JsonInlineList(modules))
      .Raw("points", sim::JsonInlineList(rows))
      .Lines();
}

// tools/bench/bench_figure.py beside the sources (or beside build/ of this binary)
std::string FindBenchFigureScript() {
  namespace fs = std::filesystem;
  std::vector<fs::path> candidates;
  if (std::string(ASAA_SOURCE_DIR).size() > 0) candidates.push_back(fs::path(ASAA_SOURCE_DIR) / "tools" / "bench" / "bench_figure.py");
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (!ec) candidates.push_back(exe.parent_path().parent_path() / "tools" / "bench" / "bench_figure.py");
  for (const fs::path& p : candidates) {
    if (fs::exists(p)) return p.string();
  }
  return "";
}

// the JSON file and the figure, as the request names them (each from the other's path when not)
void WriteScalingFiles(const ScalingRequest& r, const std::string& json, std::ostream& os) {
  std::string json_path = r.json;
  std::string plot = r.plot;
  if (plot.empty()) plot = json_path.empty() ? "bench_scaling.png" : std::filesystem::path(json_path).replace_extension(".png").string();
  if (json_path.empty()) json_path = std::filesystem::path(plot).replace_extension(".json").string();
  sim::WriteFileAtomic(json_path, json);
  const std::string script = FindBenchFigureScript();
  const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
  const int rc = script.empty() ? -1 : sim::RunProgram({py, script, json_path, plot});
  if (rc == 0) {
    os << "wrote " << json_path << " and " << plot << "\n";
  } else {
    os << "wrote " << json_path << "; no figure ("
       << (script.empty() ? "tools/bench/bench_figure.py not found" : "tools/bench/bench_figure.py failed; needs python3-matplotlib")
       << ")\n";
  }
}

}  // namespace

std::vector<ScalingPoint> ScalingPoints(const ScalingRequest& r, const sim::WorldConfig& world) {
  std::vector<ScalingPoint> points;
  auto add = [&points](const std::string& axis, const std::string& value, std::vector<std::string> sets) {
    ScalingPoint p;
    p.axis = axis;
    p.value = value;
    p.sets = std::move(sets);
    points.push_back(std::move(p));
  };
  int base = 0;  // the world's pedestrians at density_scale 1
  for (const sim::PedestrianGroupConfig& g : world.pedestrian_groups) base += g.count;
  for (const std::string& v : SplitList(r.pedestrians)) {
    const int n = ParseInt("--pedestrians", v);
    if (base == 0 && n > 0) throw OptionError("--pedestrians", "the world has no pedestrian groups to scale");
    const double scale = base > 0 ? static_cast<double>(n) / base : 0.0;
    if (scale > 10.0)
      throw OptionError("--pedestrians", "at most 10x the world's " + std::to_string(base) + ", got " + v);
    add("pedestrians", v, {"world.density_scale=" + sim::FormatDouble(scale)});
  }
  for (const std::string& v : SplitList(r.images)) {
    const size_t x = v.find('x');
    if (x == std::string::npos) throw OptionError("--images", "expected WxH sizes, got \"" + v + "\"");
    const int w = ParseInt("--images", v.substr(0, x)), h = ParseInt("--images", v.substr(x + 1));
    add("image", v, {"camera.width=" + std::to_string(w), "camera.height=" + std::to_string(h)});
  }
  for (const std::string& v : SplitList(r.maps)) {
    const int n = ParseInt("--maps", v);
    int log2 = 0;
    while ((1 << log2) < n) ++log2;
    if ((1 << log2) != n) throw OptionError("--maps", "expected powers of two (voxels per axis), got " + v);
    add("map", v, {"map.size_log2=" + std::to_string(log2)});
  }
  return points;
}

void RunScaling(const ScalingRequest& r, std::vector<ScalingPoint>* points, std::ostream& progress) {
  for (ScalingPoint& p : *points) {
    const scenarios::LoadedScenario sc = scenarios::LoadScenario(r.scenario, p.sets);
    p.pedestrians = static_cast<int>(sc.world.TotalPedestrians());
    p.width = sc.config.sensors.camera.width;
    p.height = sc.config.sensors.camera.height;
    p.map_voxels = 1 << sc.config.robot.map.size_log2;
    scenarios::EpisodeOptions eo;
    eo.paradigm = "asaa";
    eo.seed = 1;
    eo.duration_s = r.seconds;
    std::vector<std::pair<core::ModuleCpu, double>> reps;
    for (int i = 0; i < r.reps; ++i) {
      core::ModuleCpu cpu;
      eo.loop_cpu = &cpu;
      const sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
      reps.emplace_back(cpu, m.sim_time_s);
    }
    std::sort(reps.begin(), reps.end(), [](const auto& a, const auto& b) { return a.first.cpu_s < b.first.cpu_s; });
    p.cpu = reps[reps.size() / 2].first;
    p.sim_s = reps[reps.size() / 2].second;
    progress << "bench --scaling: " << p.axis << " " << p.value << " done\n";
  }
}

void RunScalingStudy(const ScalingRequest& r, std::ostream& os, std::ostream& progress) {
  // the points (the lists checked before any episode flies), then the episodes
  const double load0 = LoadAverage();
  std::vector<ScalingPoint> points = ScalingPoints(r, scenarios::LoadScenario(r.scenario).world);
  RunScaling(r, &points, progress);
  const double load = std::max(load0, LoadAverage());
  // the table, then the files
  char head[256];
  std::snprintf(head, sizeof(head),
                "closed loop (%s, asaa, seed 1): CPU ms per simulated second, by module\n"
                "(%.1f s of sim time per point, median of %d by CPU; load average %.2f)\n",
                r.scenario.c_str(), r.seconds, r.reps, load);
  os << head << ScalingTable(points);
  WriteScalingFiles(r, ScalingJson(r, points, load), os);
}

}  // namespace asaa::tools
