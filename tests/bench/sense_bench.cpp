// Benchmarks of the active-sense modules beside the paper's Table
// Tabel:TimeConsumption (Atom x7): SUD 3.1 us, camera planning 19.7 us, MOT 0.7 ms.

#include <benchmark/benchmark.h>

#include <cmath>
#include <random>
#include <vector>

#include "core/units.hpp"
#include "core/gaze/gaze_planner.hpp"
#include "core/gaze/sud.hpp"
#include "core/perception/tracker.hpp"

namespace asaa::core {
namespace {

constexpr double kFov = DegToRad(80.0);

// one SUD update (eq:L, eq:update over 16 directions) and one query
void BM_SudUpdateQuery(benchmark::State& state) {
  Sud sud(SudParams{});
  double yaw = 0.0;
  const Eigen::Vector3d dp(0.03, 0.01, 0.002);
  for (auto _ : state) {
    yaw += 0.04;
    sud.Update(dp, yaw, kFov);
    benchmark::DoNotOptimize(sud.U(yaw + 1.0));
  }
}
BENCHMARK(BM_SudUpdateQuery);

// one multi-objective planning call (19 candidates), goal, velocity and N obstacles
void BM_GazePlan(benchmark::State& state) {
  Sud sud(SudParams{});
  for (int k = 0; k < 50; ++k) sud.Update(Eigen::Vector3d(0.03, 0.0, 0.0), 0.1 * k, kFov);
  auto planner = MakeGazePlanner("multi_objective", GazeParams{});
  GazeInput in;
  in.sud = &sud;
  in.hfov_rad = kFov;
  in.current_rad = 0.3;
  in.last_planned_rad = 0.39;
  in.has_goal = true;
  in.goal_dir_W = 1.0;
  in.v_W = Eigen::Vector2d(1.0, 0.2);
  for (int j = 0; j < state.range(0); ++j)
    in.obstacles.push_back({Eigen::Vector2d(3.0 * std::cos(j), 3.0 * std::sin(j)), Eigen::Vector2d(1.0, -0.5)});
  for (auto _ : state) {
    in.current_rad += 1e-6;
    benchmark::DoNotOptimize(planner->Plan(in));
  }
}
BENCHMARK(BM_GazePlan)->Arg(0)->Arg(3)->Arg(10);

// one tracker update with 10 confirmed tracks and 10 detections
void BM_TrackerUpdate(benchmark::State& state) {
  Tracker tracker(TrackerParams{});
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, 0.15);
  std::vector<Eigen::Vector3d> p0, v;
  for (int j = 0; j < 10; ++j) {
    p0.emplace_back(2.0 * j, 3.0 * (j % 3), 0.9);
    v.emplace_back(std::cos(j), std::sin(j), 0.0);
  }
  auto dets = [&](double tt) {
    std::vector<LiftedObstacle> d(10);
    for (int j = 0; j < 10; ++j) {
      d[static_cast<std::size_t>(j)].stamp_s = tt;
      d[static_cast<std::size_t>(j)].p_W = p0[static_cast<std::size_t>(j)] + v[static_cast<std::size_t>(j)] * tt +
                                           Eigen::Vector3d(noise(rng), noise(rng), noise(rng));
      d[static_cast<std::size_t>(j)].radius_m = 0.3;
      d[static_cast<std::size_t>(j)].height_m = 1.75;
    }
    return d;
  };
  // detections precomputed so the loop times the update alone
  constexpr int kFrames = 3000;
  std::vector<std::vector<LiftedObstacle>> frames;
  for (int k = 0; k < kFrames; ++k) frames.push_back(dets(k / 30.0));
  int k = 0;
  auto restart = [&]() {
    tracker = Tracker(TrackerParams{});
    for (k = 0; k < 5; ++k) tracker.Update(k / 30.0, frames[static_cast<std::size_t>(k)]);
  };
  restart();
  for (auto _ : state) {
    if (k == kFrames) {
      state.PauseTiming();
      restart();
      state.ResumeTiming();
    }
    tracker.Update(k / 30.0, frames[static_cast<std::size_t>(k)]);
    benchmark::DoNotOptimize(tracker.Tracks().data());
    ++k;
  }
  state.counters["tracks"] = static_cast<double>(tracker.Tracks().size());
}
BENCHMARK(BM_TrackerUpdate);

}  // namespace
}  // namespace asaa::core
