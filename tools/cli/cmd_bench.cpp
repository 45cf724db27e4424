// `asaa bench [--json FILE]`: the paper's Table Tabel:TimeConsumption (Intel
// Atom x7) beside our timings for the same work, plus render-only frames/s,
// the closed-loop real-time factor on the street with `asaa` and that loop's
// CPU split per module (sim/loop_timer.hpp), all on the thread's CPU time.
// `asaa bench --scaling [--json FILE] [--plot PNG]`: how the loop's CPU per
// simulated second, per module, grows with the pedestrians, the image size
// and the map size, one short episode per point.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <random>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <time.h>

#include <CLI/CLI.hpp>

#include "core/gaze/gaze_planner.hpp"
#include "core/map/local_map.hpp"
#include "core/planning/path_planner.hpp"
#include "core/gaze/sud.hpp"
#include "core/perception/tracker.hpp"
#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/physics/pedestrians.hpp"
#include "sim/loop_timer.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensors.hpp"
#include "tools/cli/commands.hpp"

namespace asaa::tools {
namespace {

// the calling thread's CPU time (s): on a shared machine, wall times grow
// with the load, CPU times much less
double ThreadCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

// median over `reps` repetitions of the mean CPU time of `inner` calls (us)
template <class F>
double MedianMicros(int reps, int inner, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const double t0 = ThreadCpuSeconds();
    for (int i = 0; i < inner; ++i) f(i);
    t.push_back(1e6 * (ThreadCpuSeconds() - t0) / inner);
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}

Eigen::Isometry3d CameraAt(const Eigen::Vector3d& p_W, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = p_W;
  return T;
}

struct BenchResult {
  double sud_us = 0, gaze_us = 0, tracker_ms = 0, map_ms = 0, planner_ms = 0;
  double render_fps = 0, real_time_factor = 0, render_bound_ratio = 0;
  double cpu_real_time_factor = 0;  // sim time / the loop thread's CPU time
  double camera_hz = 30;
  sim::LoopCpu loop_cpu;  // the CPU split of the closed-loop run of median speed
  double loop_sim_s = 0;  // its sim time (s)
};

// "module  CPU ms per sim s  share" rows of one closed-loop split
std::string SplitTable(const sim::LoopCpu& c, double sim_s) {
  std::string out;
  char line[160];
  for (int i = 0; i < sim::kLoopModules; ++i) {
    const double s = c.module_cpu_s[static_cast<size_t>(i)];
    std::snprintf(line, sizeof(line), "  %-12s %9.2f ms  %5.1f%%\n",
                  sim::LoopModuleName(static_cast<sim::LoopModule>(i)), 1e3 * s / sim_s,
                  c.cpu_s > 0 ? 100.0 * s / c.cpu_s : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof(line), "  %-12s %9.2f ms  100.0%%  (wall %.2f ms)\n", "total",
                1e3 * c.cpu_s / sim_s, 1e3 * c.wall_s / sim_s);
  return out + line;
}

// {"map": ms, ..., "total": ms}: CPU ms per simulated second
std::string SplitJson(const sim::LoopCpu& c, double sim_s) {
  sim::JsonObject o;
  for (int i = 0; i < sim::kLoopModules; ++i) {
    o.Number(sim::LoopModuleName(static_cast<sim::LoopModule>(i)), 1e3 * c.module_cpu_s[static_cast<size_t>(i)] / sim_s);
  }
  return o.Number("total", 1e3 * c.cpu_s / sim_s).Inline();
}

// the 1-minute load average (shared machines: say how loaded it was)
double LoadAverage() {
  double l = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1.0;
    std::fclose(f);
  }
  return l;
}

BenchResult RunBench(const std::string& scenario_path, double loop_seconds) {
  BenchResult b;
  const scenarios::LoadedScenario sc = scenarios::LoadScenario(scenario_path);
  const core::PipelineParams& rp = sc.config.robot;
  const sim::CameraParams& cam = sc.config.sensors.camera;
  b.camera_hz = sc.config.rates.camera_hz;
  const core::CameraIntrinsics K =
      core::CameraIntrinsics::FromFov(cam.width, cam.height, cam.fov_deg * M_PI / 180.0);
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0);

  // SUD: one update and one query per call
  {
    core::Sud sud(rp.sud);
    double sink = 0.0;
    b.sud_us = MedianMicros(9, 20000, [&](int i) {
      sud.Update(Eigen::Vector3d(0.05 * u(rng), 0.05 * u(rng), 0.0), 0.1 * i, K.HorizontalFov());
      sink += sud.U(0.3 * i);
    });
    if (sink < -1.0) std::cout << "";
  }
  // gaze: one multi-objective planning call with 10 tracked pedestrians
  {
    core::Sud sud(rp.sud);
    for (int i = 0; i < 50; ++i) sud.Update(Eigen::Vector3d(0.02, 0.0, 0.0), 0.2 * i, K.HorizontalFov());
    auto planner = core::MakeGazePlanner("multi_objective", rp.gaze);
    core::GazeInput in;
    in.has_goal = true;
    in.goal_dir_W = 0.4;
    in.v_W = Eigen::Vector2d(1.0, 0.3);
    in.sud = &sud;
    in.hfov_rad = K.HorizontalFov();
    for (int j = 0; j < 10; ++j) {
      in.obstacles.push_back({Eigen::Vector2d(3.0 * u(rng), 3.0 * u(rng)), Eigen::Vector2d(u(rng), u(rng))});
    }
    double sink = 0.0;
    b.gaze_us = MedianMicros(9, 5000, [&](int i) {
      in.current_rad = 0.01 * (i % 100);
      sink += planner->Plan(in).angle_rad;
    });
    if (sink < -1e300) std::cout << "";
  }
  // tracker: an update with 10 tracks and 10 detections
  {
    core::Tracker tracker(rp.tracker);
    std::vector<Eigen::Vector3d> p0, v0;
    for (int j = 0; j < 10; ++j) {
      p0.emplace_back(6.0 * u(rng), 6.0 * u(rng), 0.875);
      v0.emplace_back(u(rng), u(rng), 0.0);
    }
    double t = 0.0;
    auto detections = [&](double tt) {
      std::vector<core::LiftedObstacle> d;
      for (int j = 0; j < 10; ++j) {
        core::LiftedObstacle o;
        o.stamp_s = tt;
        o.p_W = p0[j] + v0[j] * tt;
        o.radius_m = 0.3;
        o.height_m = 1.75;
        d.push_back(o);
      }
      return d;
    };
    auto step = [&] {
      t += 0.066;
      tracker.Update(t, detections(t));
    };
    for (int k = 0; k < 5; ++k) step();
    b.tracker_ms = 1e-3 * MedianMicros(9, 200, [&](int) { step(); });
  }
  // map: one rendered 320x240 street depth frame into the 64^3 map plus the EDF update
  sim::Renderer renderer(sc.world, cam.width, cam.height, cam.render_threads, cam.near_m, cam.far_m);
  {
    core::LocalMap map(rp.map);
    std::vector<core::DepthImage> frames;
    for (int k = 0; k < 8; ++k) {
      sim::DepthIdFrame f;
      const Eigen::Vector3d p(8.0 + 1.0 * k, 0.0, 1.5);
      renderer.RenderDepthId(CameraAt(p, 0.4 * u(rng)), K, &f);
      core::DepthImage d;
      d.K = K;
      d.depth_m = f.depth_m;
      frames.push_back(std::move(d));
    }
    int k = 0;
    b.map_ms = 1e-3 * MedianMicros(9, 16, [&](int) {
      const int i = k++ % 8;
      const Eigen::Vector3d p(8.0 + 1.0 * i, 0.0, 1.5);
      map.Recenter(p);
      map.InsertDepth(frames[i], CameraAt(p, 0.0), {});
      map.UpdateDistanceField();
    });
  }
  // path planning: all candidates checked against 10 tracked pedestrians
  {
    core::LocalMap map(rp.map);
    const Eigen::Vector3d p(10.0, 0.0, 1.5);
    map.Recenter(p);
    // a wall ahead that blocks most candidates
    for (double y = -3.5; y <= 3.5; y += 0.1) {
      for (double z = 0.0; z <= 3.0; z += 0.1) map.SetOccupied(Eigen::Vector3d(11.2, y, z), true);
    }
    map.UpdateDistanceField();
    std::vector<core::ObstaclePrediction> peds;
    for (int j = 0; j < 10; ++j) {
      core::ObstaclePrediction o;
      o.id = j;
      o.p_W = Eigen::Vector3d(10.0 + 2.0 * u(rng), 2.0 * u(rng), 0.875);
      o.v_W = Eigen::Vector3d(u(rng), u(rng), 0.0);
      o.P_W = 0.05 * Eigen::Matrix3d::Identity();
      peds.push_back(o);
    }
    core::PathPlanner planner(rp.planner);
    core::PlannerState s;
    s.p_W = p;
    s.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
    s.a_W.setZero();
    const Eigen::Vector3d goal(30.0, 0.0, 1.5);
    b.planner_ms = 1e-3 * MedianMicros(9, 20, [&](int) { (void)planner.Plan(0.0, s, goal, map, peds); });
  }
  // render only: what the loop renders, the street with its crowd (seed 1)
  // walking, depth and instance id at the detector's rate, depth alone at the
  // other captures; the camera flies down the street at 1 m/s
  {
    const double dt = 1.0 / b.camera_hz;
    const int id_every = std::max(1, static_cast<int>(std::lround(b.camera_hz / sc.config.rates.detector_hz)));
    sim::Pedestrians crowd(sc.world, sc.config.physics, 1);
    std::vector<std::vector<sim::PedestrianState>> snapshots;
    const sim::Schedule sched(sc.config.rates);  // the crowd stepped as the loop steps it
    const double ped_dt = static_cast<double>(sched.pedestrians.StepsToNext(0)) * sched.dt_s;
    for (int k = 0; k < 300; ++k) {
      snapshots.push_back(crowd.States());
      for (double t = 0.0; t < dt; t += ped_dt) crowd.Step(ped_dt);
    }
    sim::DepthIdFrame f;
    int k = 0;
    const double us = MedianMicros(5, 100, [&](int) {
      const int i = k++ % 300;
      renderer.SetPedestrians(snapshots[i]);
      const Eigen::Isometry3d T_WC = CameraAt(Eigen::Vector3d(5.0 + dt * i, 0.0, 1.5), 0.0);
      const bool detect = i % id_every == 0;
      const double cull_m = sim::CaptureCullDepth(sc.config.sensors, detect, renderer.PedestrianBoundRadius());
      if (detect) {
        renderer.RenderDepthId(T_WC, K, &f, cull_m);
      } else {
        renderer.RenderDepth(T_WC, K, &f, cull_m);
      }
    });
    b.render_fps = 1e6 / us;
  }
  // the closed loop: the street with asaa, the same episode three times, the
  // median real-time factor (a shared machine's speed drifts between runs)
  {
    scenarios::EpisodeOptions eo;
    eo.paradigm = "asaa";
    eo.seed = 1;
    eo.duration_s = loop_seconds;
    struct Run {
      double rtf, sim_s;
      sim::LoopCpu cpu;
    };
    std::vector<Run> runs;
    for (int r = 0; r < 3; ++r) {
      Run run{};
      eo.loop_cpu = &run.cpu;
      const sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
      run.rtf = m.real_time_factor;
      run.sim_s = m.sim_time_s;
      runs.push_back(run);
    }
    std::sort(runs.begin(), runs.end(), [](const Run& a, const Run& c) { return a.rtf < c.rtf; });
    b.real_time_factor = runs[1].rtf;
    b.loop_cpu = runs[1].cpu;
    b.loop_sim_s = runs[1].sim_s;
    // both on CPU time: the render-only frames against the loop's
    b.cpu_real_time_factor = b.loop_cpu.cpu_s > 0 ? b.loop_sim_s / b.loop_cpu.cpu_s : 0.0;
    b.render_bound_ratio = b.cpu_real_time_factor / (b.render_fps / b.camera_hz);
  }
  return b;
}

// one point of `bench --scaling`: an axis, its value and the overrides that give it
struct ScalingPoint {
  std::string axis;   // "pedestrians", "image" or "map"
  std::string value;  // as requested: "30", "320x240", "64"
  std::vector<std::string> sets;
  int pedestrians = 0, width = 0, height = 0, map_voxels = 0;  // what the run flew
  double sim_s = 0.0;
  sim::LoopCpu cpu;  // of the repetition with the median CPU time
};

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
  if (used != text.size() || v < 0) throw CLI::ValidationError(flag, "expected integers >= 0, got \"" + text + "\"");
  return v;
}

struct ScalingOptions {
  std::string scenario;
  std::string pedestrians = "0,10,30,100,300";
  std::string images = "160x120,320x240,640x480";
  std::string maps = "32,64,128";
  double seconds = 3.0;
  int reps = 3;
};

// the points of the three axes, each against the scenario's defaults elsewhere
std::vector<ScalingPoint> ScalingPoints(const ScalingOptions& o, const sim::WorldConfig& world) {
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
  for (const std::string& v : SplitList(o.pedestrians)) {
    const int n = ParseInt("--pedestrians", v);
    if (base == 0 && n > 0) throw CLI::ValidationError("--pedestrians", "the world has no pedestrian groups to scale");
    const double scale = base > 0 ? static_cast<double>(n) / base : 0.0;
    if (scale > 10.0)
      throw CLI::ValidationError("--pedestrians", "at most 10x the world's " + std::to_string(base) + ", got " + v);
    add("pedestrians", v, {"world.density_scale=" + sim::FormatDouble(scale)});
  }
  for (const std::string& v : SplitList(o.images)) {
    const size_t x = v.find('x');
    if (x == std::string::npos) throw CLI::ValidationError("--images", "expected WxH sizes, got \"" + v + "\"");
    const int w = ParseInt("--images", v.substr(0, x)), h = ParseInt("--images", v.substr(x + 1));
    add("image", v, {"camera.width=" + std::to_string(w), "camera.height=" + std::to_string(h)});
  }
  for (const std::string& v : SplitList(o.maps)) {
    const int n = ParseInt("--maps", v);
    int log2 = 0;
    while ((1 << log2) < n) ++log2;
    if ((1 << log2) != n) throw CLI::ValidationError("--maps", "expected powers of two (voxels per axis), got " + v);
    add("map", v, {"map.size_log2=" + std::to_string(log2)});
  }
  return points;
}

// flies every point `reps` times for `seconds` of sim time (street, asaa, seed 1)
void RunScaling(const ScalingOptions& o, std::vector<ScalingPoint>* points) {
  for (ScalingPoint& p : *points) {
    const scenarios::LoadedScenario sc = scenarios::LoadScenario(o.scenario, p.sets);
    p.pedestrians = static_cast<int>(sc.world.TotalPedestrians());
    p.width = sc.config.sensors.camera.width;
    p.height = sc.config.sensors.camera.height;
    p.map_voxels = 1 << sc.config.robot.map.size_log2;
    scenarios::EpisodeOptions eo;
    eo.paradigm = "asaa";
    eo.seed = 1;
    eo.duration_s = o.seconds;
    std::vector<std::pair<sim::LoopCpu, double>> reps;
    for (int r = 0; r < o.reps; ++r) {
      sim::LoopCpu cpu;
      eo.loop_cpu = &cpu;
      const sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
      reps.emplace_back(cpu, m.sim_time_s);
    }
    std::sort(reps.begin(), reps.end(), [](const auto& a, const auto& b) { return a.first.cpu_s < b.first.cpu_s; });
    p.cpu = reps[reps.size() / 2].first;
    p.sim_s = reps[reps.size() / 2].second;
    std::cerr << "bench --scaling: " << p.axis << " " << p.value << " done\n";
  }
}

std::string ScalingTable(const std::vector<ScalingPoint>& points) {
  std::string out = "axis         value      total";
  char cell[64];
  for (int i = 0; i < sim::kLoopModules; ++i) {
    std::snprintf(cell, sizeof(cell), " %11s", sim::LoopModuleName(static_cast<sim::LoopModule>(i)));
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

std::string ScalingJson(const ScalingOptions& o, const std::vector<ScalingPoint>& points, double load) {
  std::vector<std::string> modules, rows;
  for (int i = 0; i < sim::kLoopModules; ++i)
    modules.push_back(sim::JsonQuote(sim::LoopModuleName(static_cast<sim::LoopModule>(i))));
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
                       .Raw("cpu_ms_per_s", SplitJson(p.cpu, p.sim_s))
                       .Inline());
  }
  return sim::JsonObject()
      .String("scenario", o.scenario)
      .String("paradigm", "asaa")
      .Integer("seed", 1)
      .Number("sim_seconds", o.seconds)
      .Integer("reps", o.reps)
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

}  // namespace

void AddBenchCommand(CLI::App& app) {
  struct Options {
    std::string json;
    std::string scenario = "scenarios/street.yaml";
    double seconds = 20.0;
    bool scaling = false;
    ScalingOptions sc;
    std::string plot;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Per-module timings beside the paper's Table, render bound, real-time factor, the loop's CPU split; --scaling: its growth with the work");
  cmd->add_option("--json", opt->json, "Also write the figures to this JSON file");
  cmd->add_option("--scenario", opt->scenario, "Scenario for the render, closed-loop and scaling figures")->default_val(opt->scenario);
  cmd->add_option("--seconds", opt->seconds, "Sim time of each of the three closed-loop runs (s)")->default_val(20.0)->check(CLI::PositiveNumber);
  cmd->add_flag("--scaling", opt->scaling, "Instead: the loop's CPU per sim second, per module, against pedestrians, image size and map size");
  cmd->add_option("--scaling-seconds", opt->sc.seconds, "--scaling: sim time of each episode (s)")->default_val(3.0)->check(CLI::PositiveNumber);
  cmd->add_option("--reps", opt->sc.reps, "--scaling: episodes per point (the median by CPU time is kept)")->default_val(3)->check(CLI::Range(1, 99));
  cmd->add_option("--pedestrians", opt->sc.pedestrians, "--scaling: pedestrian counts (world.density_scale times the world's groups)")->default_val(opt->sc.pedestrians);
  cmd->add_option("--images", opt->sc.images, "--scaling: image sizes WxH (camera.width, camera.height)")->default_val(opt->sc.images);
  cmd->add_option("--maps", opt->sc.maps, "--scaling: map voxels per axis, powers of two (map.size_log2)")->default_val(opt->sc.maps);
  cmd->add_option("--plot", opt->plot, "--scaling: write the figure here (default: the --json path with .png, else bench_scaling.png)");
  cmd->callback([opt] {
    if (opt->scaling) {
      opt->sc.scenario = opt->scenario;
      const double load0 = LoadAverage();
      std::vector<ScalingPoint> points = ScalingPoints(opt->sc, scenarios::LoadScenario(opt->scenario).world);
      RunScaling(opt->sc, &points);
      const double load = std::max(load0, LoadAverage());
      char head[256];
      std::snprintf(head, sizeof(head),
                    "closed loop (%s, asaa, seed 1): CPU ms per simulated second, by module\n"
                    "(%.1f s of sim time per point, median of %d by CPU; load average %.2f)\n",
                    opt->scenario.c_str(), opt->sc.seconds, opt->sc.reps, load);
      std::cout << head << ScalingTable(points);
      const std::string json = ScalingJson(opt->sc, points, load);
      std::string json_path = opt->json;
      std::string plot = opt->plot;
      if (plot.empty()) plot = json_path.empty() ? "bench_scaling.png" : std::filesystem::path(json_path).replace_extension(".png").string();
      if (json_path.empty()) json_path = std::filesystem::path(plot).replace_extension(".json").string();
      sim::WriteFileAtomic(json_path, json);
      const std::string script = FindBenchFigureScript();
      const std::string py = std::filesystem::exists("/usr/bin/python3") ? "/usr/bin/python3" : "python3";
      const int rc = script.empty() ? -1 : sim::RunProgram({py, script, json_path, plot});
      if (rc == 0) {
        std::cout << "wrote " << json_path << " and " << plot << "\n";
      } else {
        std::cout << "wrote " << json_path << "; no figure ("
                  << (script.empty() ? "tools/bench/bench_figure.py not found" : "tools/bench/bench_figure.py failed; needs python3-matplotlib")
                  << ")\n";
      }
      return;
    }
    const BenchResult b = RunBench(opt->scenario, opt->seconds);
    char buf[2048];
    std::snprintf(buf, sizeof(buf),
                  "module              paper (Atom x7)   ASAA-Sim (1 core)   speed-up\n"
                  "SUD                 3.1 us            %8.3f us          %6.0fx\n"
                  "camera planning     19.7 us           %8.3f us          %6.0fx\n"
                  "tracker (MOT)       0.7 ms            %8.4f ms          %6.0fx\n"
                  "map building        49.4 ms           %8.3f ms          %6.0fx\n"
                  "path planning       52.3 ms           %8.3f ms          %6.0fx\n"
                  "render (street and crowd, as the loop)%8.0f frames/s (CPU time)\n"
                  "closed loop (street, asaa; median of 3)%7.2fx real time (wall), %.2fx on CPU time\n"
                  "render-only bound at %.0f Hz           %8.2fx real time (loop reaches %.0f%% on CPU time)\n",
                  b.sud_us, 3.1 / b.sud_us, b.gaze_us, 19.7 / b.gaze_us, b.tracker_ms,
                  0.7 / b.tracker_ms, b.map_ms, 49.4 / b.map_ms, b.planner_ms, 52.3 / b.planner_ms,
                  b.render_fps, b.real_time_factor, b.cpu_real_time_factor, b.camera_hz, b.render_fps / b.camera_hz,
                  100.0 * b.render_bound_ratio);
    std::cout << buf;
    std::snprintf(buf, sizeof(buf),
                  "closed loop CPU split (the median run, %.0f s; load average %.2f): CPU ms per sim second\n",
                  b.loop_sim_s, LoadAverage());
    std::cout << buf << SplitTable(b.loop_cpu, b.loop_sim_s);
    if (!opt->json.empty()) {
      const std::string json = sim::JsonObject()
                                   .Number("sud_us", b.sud_us)
                                   .Number("gaze_us", b.gaze_us)
                                   .Number("tracker_ms", b.tracker_ms)
                                   .Number("map_ms", b.map_ms)
                                   .Number("planner_ms", b.planner_ms)
                                   .Number("render_fps", b.render_fps)
                                   .Number("real_time_factor", b.real_time_factor)
                                   .Number("cpu_real_time_factor", b.cpu_real_time_factor)
                                   .Number("render_bound_ratio", b.render_bound_ratio)
                                   .Raw("loop_cpu_ms_per_s", SplitJson(b.loop_cpu, b.loop_sim_s))
                                   .Lines();
      sim::WriteFileAtomic(opt->json, json);
    }
  });
}

}  // namespace asaa::tools
