#include "core/units.hpp"
#include "tools/bench/bench.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include "core/gaze/gaze_planner.hpp"
#include "core/gaze/sud.hpp"
#include "core/map/local_map.hpp"
#include "core/perception/tracker.hpp"
#include "core/planning/path_planner.hpp"
#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/physics/pedestrians.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensors.hpp"

namespace asaa::tools {
namespace {

using core::ThreadCpuSeconds;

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

// the inputs' random numbers, in [-1, 1], one stream through all the steps (seed 42)
struct BenchRandom {
  std::mt19937_64 rng{42};
  std::uniform_real_distribution<double> u{-1.0, 1.0};
  double operator()() { return u(rng); }
};

// SUD: one update and one query per call (us)
double SudMicros(const core::PipelineParams& rp, const core::CameraIntrinsics& K, BenchRandom& u) {
  core::Sud sud(rp.sud);
  double sink = 0.0;
  const double us = MedianMicros(9, 20000, [&](int i) {
    sud.Update(Eigen::Vector3d(0.05 * u(), 0.05 * u(), 0.0), 0.1 * i, K.HorizontalFov());
    sink += sud.U(0.3 * i);
  });
  if (sink < -1.0) std::printf("%s", "");
  return us;
}

// gaze: one multi-objective planning call with 10 tracked pedestrians (us)
double GazeMicros(const core::PipelineParams& rp, const core::CameraIntrinsics& K, BenchRandom& u) {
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
    in.obstacles.push_back({Eigen::Vector2d(3.0 * u(), 3.0 * u()), Eigen::Vector2d(u(), u())});
  }
  double sink = 0.0;
  const double us = MedianMicros(9, 5000, [&](int i) {
    in.current_rad = 0.01 * (i % 100);
    sink += planner->Plan(in).angle_rad;
  });
  if (sink < -1e300) std::printf("%s", "");
  return us;
}

// tracker: an update with 10 tracks and 10 detections (ms)
double TrackerMillis(const core::PipelineParams& rp, BenchRandom& u) {
  core::Tracker tracker(rp.tracker);
  std::vector<Eigen::Vector3d> p0, v0;
  for (int j = 0; j < 10; ++j) {
    p0.emplace_back(6.0 * u(), 6.0 * u(), 0.875);
    v0.emplace_back(u(), u(), 0.0);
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
  return 1e-3 * MedianMicros(9, 200, [&](int) { step(); });
}

// map: one rendered street depth frame into the map plus the EDF update (ms)
double MapMillis(const core::PipelineParams& rp, const core::CameraIntrinsics& K, sim::Renderer& renderer,
                 BenchRandom& u) {
  core::LocalMap map(rp.map);
  std::vector<core::DepthImage> frames;
  for (int k = 0; k < 8; ++k) {
    sim::DepthIdFrame f;
    const Eigen::Vector3d p(8.0 + 1.0 * k, 0.0, 1.5);
    renderer.RenderDepthId(CameraAt(p, 0.4 * u()), K, &f);
    core::DepthImage d;
    d.K = K;
    d.depth_m = f.depth_m;
    frames.push_back(std::move(d));
  }
  int k = 0;
  return 1e-3 * MedianMicros(9, 16, [&](int) {
    const int i = k++ % 8;
    const Eigen::Vector3d p(8.0 + 1.0 * i, 0.0, 1.5);
    map.Recenter(p);
    map.InsertDepth(frames[i], CameraAt(p, 0.0), {});
    map.UpdateDistanceField();
  });
}

// path planning: all candidates checked against 10 tracked pedestrians (ms)
double PlannerMillis(const core::PipelineParams& rp, BenchRandom& u) {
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
    o.p_W = Eigen::Vector3d(10.0 + 2.0 * u(), 2.0 * u(), 0.875);
    o.v_W = Eigen::Vector3d(u(), u(), 0.0);
    o.P_W = 0.05 * Eigen::Matrix3d::Identity();
    peds.push_back(o);
  }
  core::PathPlanner planner(rp.planner);
  core::PlannerState s;
  s.p_W = p;
  s.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  s.a_W.setZero();
  const Eigen::Vector3d goal(30.0, 0.0, 1.5);
  return 1e-3 * MedianMicros(9, 20, [&](int) { (void)planner.Plan(0.0, s, goal, map, peds); });
}

// render only: what the loop renders, the scenario's world with its crowd
// (seed 1) walking, depth and instance id at the detector's rate, depth
// alone at the other captures; the camera flies from the task's start toward
// its goal at 1 m/s (stopping there), its yaw sweeping 45 degrees either side
// as a gaze does (frames per CPU second)
double RenderFps(const scenarios::LoadedScenario& sc, const core::CameraIntrinsics& K, sim::Renderer& renderer,
                 double camera_hz) {
  const double dt = 1.0 / camera_hz;
  const int id_every = std::max(1, static_cast<int>(std::lround(camera_hz / sc.config.rates.detector_hz)));
  sim::Pedestrians crowd(sc.world, sc.config.physics, 1);
  std::vector<std::vector<sim::PedestrianState>> snapshots;
  const sim::Schedule sched(sc.config.rates);  // the crowd stepped as the loop steps it
  const double ped_dt = static_cast<double>(sched.pedestrians.StepsToNext(0)) * sched.dt_s;
  for (int k = 0; k < 300; ++k) {
    snapshots.push_back(crowd.States());
    for (double t = 0.0; t < dt; t += ped_dt) crowd.Step(ped_dt);
  }
  const scenarios::TaskConfig& task = sc.config.task;
  const Eigen::Vector3d to_goal = task.goal_W - task.start_W;
  const double heading = std::atan2(to_goal.y(), to_goal.x());
  sim::DepthIdFrame f;
  int k = 0;
  const double us = MedianMicros(5, 100, [&](int) {
    const int i = k++ % 300;
    renderer.SetPedestrians(snapshots[i]);
    const double t = dt * i;
    const Eigen::Vector3d p_W = task.start_W + to_goal.normalized() * std::min(t, to_goal.norm());
    const Eigen::Isometry3d T_WC = CameraAt(p_W, heading + 0.25 * core::kPi * std::sin(0.5 * t));
    const bool detect = i % id_every == 0;
    const double cull_m = sim::CaptureCullDepth(sc.config.sensors, detect, renderer.PedestrianBoundRadius());
    if (detect) {
      renderer.RenderDepthId(T_WC, K, &f, cull_m);
    } else {
      renderer.RenderDepth(T_WC, K, &f, cull_m);
    }
  });
  return 1e6 / us;
}

// one closed loop (asaa, seed 1) of a scenario
struct LoopRun {
  double rtf = 0, sim_s = 0;
  core::ModuleCpu cpu;
  [[nodiscard]] double CpuPerSimS() const { return sim_s > 0 ? cpu.cpu_s / sim_s : 0.0; }
};

// the same episode three times, the run of median `key` (a shared machine's
// speed drifts between runs)
template <class Key>
LoopRun MedianLoop(const scenarios::LoadedScenario& sc, double seconds, Key key) {
  scenarios::EpisodeOptions eo;
  eo.paradigm = "asaa";
  eo.seed = 1;
  eo.duration_s = seconds;
  std::vector<LoopRun> runs;
  for (int r = 0; r < 3; ++r) {
    LoopRun run;
    eo.loop_cpu = &run.cpu;
    const sim::RunMetrics m = scenarios::RunEpisode(sc, eo);
    run.rtf = m.real_time_factor;
    run.sim_s = m.sim_time_s;
    runs.push_back(run);
  }
  std::sort(runs.begin(), runs.end(), [&](const LoopRun& a, const LoopRun& c) { return key(a) < key(c); });
  return runs[1];
}

// the closed loop of the module table's scenario, by the median real-time
// factor; sets the loop's figures of *b (after render_fps)
void ClosedLoop(const scenarios::LoadedScenario& sc, double loop_seconds, BenchResult* b) {
  const LoopRun run = MedianLoop(sc, loop_seconds, [](const LoopRun& r) { return r.rtf; });
  b->real_time_factor = run.rtf;
  b->loop_cpu = run.cpu;
  b->loop_sim_s = run.sim_s;
  // both on CPU time: the render-only frames against the loop's
  b->cpu_real_time_factor = b->loop_cpu.cpu_s > 0 ? b->loop_sim_s / b->loop_cpu.cpu_s : 0.0;
  b->render_bound_ratio = b->cpu_real_time_factor / (b->render_fps / b->camera_hz);
}

// the figure that matters: each scenario's loop for each map.free_space, by
// the median CPU per simulated second, beside its render-only bound
std::vector<LoopFigure> Loops(const BenchRequest& request) {
  std::vector<LoopFigure> out;
  for (const std::string& path : request.loop_scenarios) {
    double render_cpu_per_sim_s = 0.0;
    for (const std::string& free_space : request.free_spaces) {
      const scenarios::LoadedScenario sc = scenarios::LoadScenario(path, {"map.free_space=" + free_space});
      if (render_cpu_per_sim_s == 0.0) {
        const sim::CameraParams& cam = sc.config.sensors.camera;
        const core::CameraIntrinsics K =
            core::CameraIntrinsics::FromFov(cam.width, cam.height, core::DegToRad(cam.fov_deg));
        sim::Renderer renderer(sc.world, cam.width, cam.height, cam.render_threads, cam.near_m, cam.far_m);
        render_cpu_per_sim_s = sc.config.rates.camera_hz / RenderFps(sc, K, renderer, sc.config.rates.camera_hz);
      }
      const LoopRun run = MedianLoop(sc, request.seconds, [](const LoopRun& r) { return r.CpuPerSimS(); });
      LoopFigure f;
      f.scenario = path;
      f.free_space = free_space;
      f.cpu_per_sim_s = run.CpuPerSimS();
      f.render_cpu_per_sim_s = render_cpu_per_sim_s;
      f.map_ms_per_frame = 1e-3 * run.cpu.MeanUs(core::Module::kMap);
      out.push_back(f);
    }
  }
  return out;
}

std::string LoopsTable(const std::vector<LoopFigure>& loops, double seconds) {
  char line[256];
  std::snprintf(line, sizeof(line),
                "the loops' CPU per simulated second (asaa, seed 1, %.0f s, median of 3; load average %.2f)\n"
                "%-24s %-11s %13s %13s %14s %13s\n",
                seconds, LoadAverage(), "scenario", "free_space", "loop CPU s/s", "render-only", "loop at bound",
                "map ms/frame");
  std::string out = line;
  for (const LoopFigure& f : loops) {
    std::snprintf(line, sizeof(line), "%-24s %-11s %13.4f %13.4f %13.0f%% %13.3f\n", f.scenario.c_str(),
                  f.free_space.c_str(), f.cpu_per_sim_s, f.render_cpu_per_sim_s, 100.0 * f.BoundShare(),
                  f.map_ms_per_frame);
    out += line;
  }
  return out;
}

std::string LoopsJson(const std::vector<LoopFigure>& loops) {
  std::string out = "[";
  for (std::size_t i = 0; i < loops.size(); ++i) {
    const LoopFigure& f = loops[i];
    out += (i ? ", " : "") + sim::JsonObject()
                                 .String("scenario", f.scenario)
                                 .String("free_space", f.free_space)
                                 .Number("cpu_s_per_sim_s", f.cpu_per_sim_s)
                                 .Number("render_only_cpu_s_per_sim_s", f.render_cpu_per_sim_s)
                                 .Number("bound_share", f.BoundShare())
                                 .Number("map_ms_per_frame", f.map_ms_per_frame)
                                 .Inline();
  }
  return out + "]";
}

// "module  CPU ms per sim s  share" rows of one closed-loop split
std::string SplitTable(const core::ModuleCpu& c, double sim_s) {
  std::string out;
  char line[160];
  for (int i = 0; i < core::kModules; ++i) {
    const double s = c.module_cpu_s[static_cast<size_t>(i)];
    std::snprintf(line, sizeof(line), "  %-12s %9.2f ms  %5.1f%%\n",
                  core::ModuleName(static_cast<core::Module>(i)), 1e3 * s / sim_s,
                  c.cpu_s > 0 ? 100.0 * s / c.cpu_s : 0.0);
    out += line;
  }
  std::snprintf(line, sizeof(line), "  %-12s %9.2f ms  100.0%%  (wall %.2f ms)\n", "total",
                1e3 * c.cpu_s / sim_s, 1e3 * c.wall_s / sim_s);
  return out + line;
}

// the table beside the paper's (Atom x7), then the loop's CPU split
void PrintBench(const BenchResult& b, std::ostream& os) {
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
  os << buf;
  std::snprintf(buf, sizeof(buf),
                "closed loop CPU split (the median run, %.0f s; load average %.2f): CPU ms per sim second\n",
                b.loop_sim_s, LoadAverage());
  os << buf << SplitTable(b.loop_cpu, b.loop_sim_s);
}

std::string BenchJson(const BenchResult& b) {
  return sim::JsonObject()
      .Number("sud_us", b.sud_us)
      .Number("gaze_us", b.gaze_us)
      .Number("tracker_ms", b.tracker_ms)
      .Number("map_ms", b.map_ms)
      .Number("planner_ms", b.planner_ms)
      .Number("render_fps", b.render_fps)
      .Number("real_time_factor", b.real_time_factor)
      .Number("cpu_real_time_factor", b.cpu_real_time_factor)
      .Number("render_bound_ratio", b.render_bound_ratio)
      .Raw("loop_cpu_ms_per_s", LoopSplitJson(b.loop_cpu, b.loop_sim_s))
      .Raw("loops", LoopsJson(b.loops))
      .Lines();
}

}  // namespace

double LoadAverage() {
  double l = -1.0;
  if (FILE* f = std::fopen("/proc/loadavg", "r")) {
    if (std::fscanf(f, "%lf", &l) != 1) l = -1.0;
    std::fclose(f);
  }
  return l;
}

std::string LoopSplitJson(const core::ModuleCpu& c, double sim_s) {
  sim::JsonObject o;
  for (int i = 0; i < core::kModules; ++i) {
    o.Number(core::ModuleName(static_cast<core::Module>(i)), 1e3 * c.module_cpu_s[static_cast<size_t>(i)] / sim_s);
  }
  return o.Number("total", 1e3 * c.cpu_s / sim_s).Inline();
}

BenchResult RunBench(const BenchRequest& request) {
  BenchResult b;
  const scenarios::LoadedScenario sc = scenarios::LoadScenario(request.scenario);
  const core::PipelineParams& rp = sc.config.robot;
  const sim::CameraParams& cam = sc.config.sensors.camera;
  b.camera_hz = sc.config.rates.camera_hz;
  const core::CameraIntrinsics K =
      core::CameraIntrinsics::FromFov(cam.width, cam.height, core::DegToRad(cam.fov_deg));
  BenchRandom u;

  // the modules of the paper's table, one at a time
  b.sud_us = SudMicros(rp, K, u);
  b.gaze_us = GazeMicros(rp, K, u);
  b.tracker_ms = TrackerMillis(rp, u);
  sim::Renderer renderer(sc.world, cam.width, cam.height, cam.render_threads, cam.near_m, cam.far_m);
  b.map_ms = MapMillis(rp, K, renderer, u);
  b.planner_ms = PlannerMillis(rp, u);
  // the renderer alone, then the whole loop
  b.render_fps = RenderFps(sc, K, renderer, b.camera_hz);
  ClosedLoop(sc, request.seconds, &b);
  b.loops = Loops(request);
  return b;
}

void Bench(const BenchRequest& request, std::ostream& os) {
  const BenchResult b = RunBench(request);
  PrintBench(b, os);
  os << LoopsTable(b.loops, request.seconds);
  if (!request.json.empty()) sim::WriteFileAtomic(request.json, BenchJson(b));
}

}  // namespace asaa::tools
