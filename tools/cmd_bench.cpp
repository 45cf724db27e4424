// `asaa bench [--json FILE]`: the paper's Table Tabel:TimeConsumption (Intel
// Atom x7) beside our timings for the same work, plus render-only frames/s
// and the closed-loop real-time factor on the street with `asaa`.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "core/gaze/gaze_planner.hpp"
#include "core/map/local_map.hpp"
#include "core/planning/path_planner.hpp"
#include "core/gaze/sud.hpp"
#include "core/perception/tracker.hpp"
#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/physics/pedestrians.hpp"
#include "sim/render/renderer.hpp"
#include "tools/commands.hpp"

namespace asaa::tools {
namespace {

using Clock = std::chrono::steady_clock;

// median over `reps` repetitions of the mean time of `inner` calls (us)
template <class F>
double MedianMicros(int reps, int inner, F&& f) {
  std::vector<double> t;
  for (int r = 0; r < reps; ++r) {
    const auto t0 = Clock::now();
    for (int i = 0; i < inner; ++i) f(i);
    t.push_back(std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / inner);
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
  double camera_hz = 30;
};

BenchResult RunBench(const std::string& scenario_path, double loop_seconds) {
  BenchResult b;
  const scenarios::LoadedScenario sc = scenarios::LoadScenario(scenario_path);
  const core::PipelineParams& rp = sc.config.robot;
  const sim::CameraParams& cam = sc.config.sensors.camera;
  b.camera_hz = cam.rate_hz;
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
    for (int k = 0; k < 300; ++k) {
      snapshots.push_back(crowd.States());
      const sim::PhysicsParams& ph = sc.config.physics;  // stepped as the world steps it
      const double ped_dt = ph.dt_s * ph.ped_update_every;
      for (double t = 0.0; t < dt; t += ped_dt) crowd.Step(ped_dt);
    }
    sim::DepthIdFrame f;
    int k = 0;
    const double us = MedianMicros(5, 100, [&](int) {
      const int i = k++ % 300;
      renderer.SetPedestrians(snapshots[i]);
      const Eigen::Isometry3d T_WC = CameraAt(Eigen::Vector3d(5.0 + dt * i, 0.0, 1.5), 0.0);
      if (i % id_every == 0) {
        renderer.RenderDepthId(T_WC, K, &f);
      } else {
        renderer.RenderDepth(T_WC, K, &f);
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
    std::vector<double> rtf;
    for (int r = 0; r < 3; ++r) rtf.push_back(scenarios::RunEpisode(sc, eo).real_time_factor);
    std::sort(rtf.begin(), rtf.end());
    b.real_time_factor = rtf[1];
    b.render_bound_ratio = b.real_time_factor / (b.render_fps / b.camera_hz);
  }
  return b;
}

}  // namespace

void AddBenchCommand(CLI::App& app) {
  struct Options {
    std::string json;
    std::string scenario = "scenarios/street.yaml";
    double seconds = 20.0;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Per-module timings beside the paper's Table, render bound, real-time factor");
  cmd->add_option("--json", opt->json, "Also write the figures to this JSON file");
  cmd->add_option("--scenario", opt->scenario, "Scenario for the render and closed-loop figures")->default_val(opt->scenario);
  cmd->add_option("--seconds", opt->seconds, "Sim time of each of the three closed-loop runs (s)")->default_val(20.0)->check(CLI::PositiveNumber);
  cmd->callback([opt] {
    const BenchResult b = RunBench(opt->scenario, opt->seconds);
    char buf[2048];
    std::snprintf(buf, sizeof(buf),
                  "module              paper (Atom x7)   ASAA-Sim (1 core)   speed-up\n"
                  "SUD                 3.1 us            %8.3f us          %6.0fx\n"
                  "camera planning     19.7 us           %8.3f us          %6.0fx\n"
                  "tracker (MOT)       0.7 ms            %8.4f ms          %6.0fx\n"
                  "map building        49.4 ms           %8.3f ms          %6.0fx\n"
                  "path planning       52.3 ms           %8.3f ms          %6.0fx\n"
                  "render (street and crowd, as the loop)%8.0f frames/s\n"
                  "closed loop (street, asaa; median of 3)%7.2fx real time\n"
                  "render-only bound at %.0f Hz           %8.2fx real time (loop reaches %.0f%%)\n",
                  b.sud_us, 3.1 / b.sud_us, b.gaze_us, 19.7 / b.gaze_us, b.tracker_ms,
                  0.7 / b.tracker_ms, b.map_ms, 49.4 / b.map_ms, b.planner_ms, 52.3 / b.planner_ms,
                  b.render_fps, b.real_time_factor, b.camera_hz, b.render_fps / b.camera_hz,
                  100.0 * b.render_bound_ratio);
    std::cout << buf;
    if (!opt->json.empty()) {
      using sim::FormatDouble;
      const std::string json = "{\n  \"sud_us\": " + FormatDouble(b.sud_us) +
                               ",\n  \"gaze_us\": " + FormatDouble(b.gaze_us) +
                               ",\n  \"tracker_ms\": " + FormatDouble(b.tracker_ms) +
                               ",\n  \"map_ms\": " + FormatDouble(b.map_ms) +
                               ",\n  \"planner_ms\": " + FormatDouble(b.planner_ms) +
                               ",\n  \"render_fps\": " + FormatDouble(b.render_fps) +
                               ",\n  \"real_time_factor\": " + FormatDouble(b.real_time_factor) +
                               ",\n  \"render_bound_ratio\": " + FormatDouble(b.render_bound_ratio) +
                               "\n}\n";
      sim::WriteFileAtomic(opt->json, json);
    }
  });
}

}  // namespace asaa::tools
