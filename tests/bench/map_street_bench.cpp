// Map building on real street frames: 70 consecutive 30 Hz depth frames of
// worlds/street.yaml rendered with its pedestrians, made noisy by the default
// stereo depth model (as sim::Sensors does), from a camera flying down the
// street at 1.5 m/s with the head sweeping; exclusion boxes (clear_box_m) on
// the true pedestrians within the detector's 10 m, centred at half their
// height as the tracker places them. The first 10 frames warm the map; an
// iteration inserts the other 60 (InsertDepth + UpdateDistanceField, as
// core/pipeline.cpp) into a copy of the warm map; the insertion and the field
// are also timed alone. Counters: frame_time (s per
// frame) and a checksum of the final map (log-odds and field) to compare
// builds bit for bit (print it exactly with --benchmark_format=json).

#include "core/hash.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/map/local_map.hpp"
#include "tests/core/map/box_scene.hpp"
#include "sim/sensors/depth_model.hpp"
#include "sim/physics/pedestrians.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensor_params.hpp"
#include "sim/config/yaml_config.hpp"
#include "core/units.hpp"

namespace asaa {
namespace {

using ::asaa::core::kPi;
constexpr int kWarmFrames = 10;
constexpr int kTimedFrames = 60;

struct Frame {
  core::DepthImage depth;
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  std::vector<Eigen::AlignedBox3d> exclusion_W;
};

// camera at time t (s) of the flight: down the street at 1.5 m/s from x = 8 m,
// a slight weave, the head sweeping +-60 deg at 0.4 Hz; yaw rate (rad/s) out
Eigen::Isometry3d CameraAt(double t, double* yaw_rate) {
  const double w = 2.0 * kPi * 0.4;
  const double yaw = (core::DegToRad(60.0)) * std::sin(w * t);
  *yaw_rate = (core::DegToRad(60.0)) * w * std::cos(w * t);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(8.0 + 1.5 * t, 0.3 * std::sin(0.7 * t), 1.5 + 0.05 * std::sin(2.0 * t));
  return T;
}

// the recorded frames (built once: rendering takes ~10 ms a frame)
const std::vector<Frame>& StreetFrames() {
  static const std::vector<Frame> frames = [] {
    const sim::WorldConfig world =
        config::LoadYamlFile<sim::WorldConfig>(std::string(ASAA_SOURCE_DIR) + "/worlds/street.yaml");
    sim::PhysicsParams physics;
    sim::Pedestrians peds(world, physics, 1);
    const sim::SensorParams sensors;
    const auto K = core::CameraIntrinsics::FromFov(sensors.camera.width, sensors.camera.height,
                                                   core::DegToRad(sensors.camera.fov_deg));
    sim::Renderer renderer(world, K.width, K.height, 0, sensors.camera.near_m, sensors.camera.far_m);
    const sim::DepthModel depth_model(sensors.stereo, K);
    std::mt19937_64 rng(1);
    const core::MapParams map_params;
    // pedestrians walk 5 s before the flight starts (100 Hz steps)
    constexpr double kDt = 0.01;
    for (int s = 0; s < 500; ++s) peds.Step(kDt);
    std::vector<Frame> out;
    sim::DepthIdFrame truth;
    for (int k = 0; k < kWarmFrames + kTimedFrames; ++k) {
      if (k > 0)
        for (int s = 0; s < 3; ++s) peds.Step(kDt);  // ~30 Hz
      const double t = k * 3 * kDt;
      Frame f;
      double yaw_rate = 0.0;
      f.T_WC = CameraAt(t, &yaw_rate);
      renderer.SetPedestrians(peds.States());
      renderer.RenderDepth(f.T_WC, K, &truth);
      f.depth.stamp_s = t;
      f.depth.K = K;
      depth_model.Apply(truth, yaw_rate, &rng, &f.depth.depth_m);
      const Eigen::Vector3d half = 0.5 * map_params.clear_box_m;
      for (const sim::PedestrianState& p : peds.States()) {
        const Eigen::Vector3d c(p.p_W.x(), p.p_W.y(), 0.5 * p.height_m);
        if ((c.head<2>() - f.T_WC.translation().head<2>()).norm() > sensors.detector.max_range_m) continue;
        f.exclusion_W.emplace_back(c - half, c + half);
      }
      out.push_back(std::move(f));
    }
    return out;
  }();
  return frames;
}

// the least of the repetitions (the machine is shared: the others carry noise)
double Min(const std::vector<double>& v) { return *std::min_element(v.begin(), v.end()); }

void Insert(const Frame& f, core::LocalMap* map) {
  map->Recenter(f.T_WC.translation());
  map->InsertDepth(f.depth, f.T_WC, f.exclusion_W);
  map->UpdateDistanceField();
}

// FNV-1a over the log-odds and squared distances of the whole map window
double Checksum(const core::LocalMap& map) {
  uint64_t h = core::kFnv1a64Basis;
  auto mix = [&h](float v) {
    char b[sizeof v];
    std::memcpy(b, &v, sizeof v);
    h = core::Fnv1a64(std::string_view(b, sizeof b), h);
  };
  core::testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    mix(map.LogOdds(i));
    mix(map.SquaredDistanceVoxels(i));
  });
  return static_cast<double>(h >> 12);  // 52 bits: exact in a double
}

// the timed frames inserted by insert(frame, map), into a copy of the map
// warmed by the first frames, once per iteration
template <class F>
core::LocalMap TimeFrames(benchmark::State& state, const std::vector<Frame>& frames, F&& insert,
                          const core::MapParams& params = core::MapParams()) {
  core::LocalMap warm{params};
  for (int k = 0; k < kWarmFrames; ++k) Insert(frames[static_cast<size_t>(k)], &warm);
  core::LocalMap map = warm;
  for (auto _ : state) {
    state.PauseTiming();
    map = warm;
    state.ResumeTiming();
    for (int k = kWarmFrames; k < kWarmFrames + kTimedFrames; ++k) insert(frames[static_cast<size_t>(k)], &map);
    benchmark::ClobberMemory();
  }
  state.counters["frame_time"] = benchmark::Counter(
      kTimedFrames, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  return map;
}

// InsertDepth + UpdateDistanceField per frame, 60 frames per iteration into
// a warm map; with the exclusion boxes (boxes:1) or without (boxes:0), rays
// walked by map.ray_walk dda (bresenham:0, the default) or bresenham (bresenham:1)
void BM_StreetFramesInsertAndEdf(benchmark::State& state) {
  std::vector<Frame> frames = StreetFrames();
  if (state.range(0) == 0)
    for (Frame& f : frames) f.exclusion_W.clear();
  core::MapParams params;
  if (state.range(1) == 1) params.ray_walk = asaa::core::RayWalk::kBresenham;
  const core::LocalMap map = TimeFrames(state, frames, Insert, params);
  size_t boxes = 0;
  for (const Frame& f : frames) boxes += f.exclusion_W.size();
  state.counters["boxes_per_frame"] = static_cast<double>(boxes) / static_cast<double>(frames.size());
  state.counters["checksum"] = Checksum(map);
}
BENCHMARK(BM_StreetFramesInsertAndEdf)
    ->ArgNames({"boxes", "bresenham"})
    ->Args({1, 0})
    ->Args({0, 0})
    ->Args({1, 1})
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

// InsertDepth alone on the same frames (the field left stale)
void BM_StreetFramesInsertOnly(benchmark::State& state) {
  const std::vector<Frame>& frames = StreetFrames();
  TimeFrames(state, frames, [](const Frame& f, core::LocalMap* map) {
    map->Recenter(f.T_WC.translation());
    map->InsertDepth(f.depth, f.T_WC, f.exclusion_W);
  });
}
BENCHMARK(BM_StreetFramesInsertOnly)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

// InsertDepth alone on the same frames by free-space rule: map.free_space
// rays (projective:0, the default) or projective (projective:1); counters:
// voxels projected per frame, a checksum of the final map
void BM_StreetFramesInsertFreeSpace(benchmark::State& state) {
  const std::vector<Frame>& frames = StreetFrames();
  core::MapParams params;
  params.free_space = state.range(0) == 1 ? asaa::core::FreeSpace::kProjective : asaa::core::FreeSpace::kRays;
  double projected = 0.0;
  const core::LocalMap map = TimeFrames(
      state, frames,
      [&projected](const Frame& f, core::LocalMap* m) {
        m->Recenter(f.T_WC.translation());
        m->InsertDepth(f.depth, f.T_WC, f.exclusion_W);
        projected += static_cast<double>(m->LastProjectedVoxels());
      },
      params);
  state.counters["projected_voxels_per_frame"] =
      benchmark::Counter(projected / kTimedFrames, benchmark::Counter::kAvgIterations);
  state.counters["checksum"] = Checksum(map);
}
BENCHMARK(BM_StreetFramesInsertFreeSpace)
    ->ArgName("projective")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->ComputeStatistics("min", Min);

// UpdateDistanceField alone on the same frames (Recenter and InsertDepth of
// each frame untimed): the field's share of a frame
void BM_StreetFramesFieldOnly(benchmark::State& state) {
  const std::vector<Frame>& frames = StreetFrames();
  TimeFrames(state, frames, [&state](const Frame& f, core::LocalMap* map) {
    state.PauseTiming();
    map->Recenter(f.T_WC.translation());
    map->InsertDepth(f.depth, f.T_WC, f.exclusion_W);
    state.ResumeTiming();
    map->UpdateDistanceField();
  });
}
BENCHMARK(BM_StreetFramesFieldOnly)->Unit(benchmark::kMillisecond)->ComputeStatistics("min", Min);

}  // namespace
}  // namespace asaa
