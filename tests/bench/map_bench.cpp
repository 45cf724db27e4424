// Map building beside the paper's Table (Atom x7: 49.4 ms for one frame).

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <benchmark/benchmark.h>

#include "core/units.hpp"
#include "core/map/local_map.hpp"
#include "tests/core/map/box_scene.hpp"

namespace asaa::core {
namespace {

// a 320x240 frame of a wall at 5.5 m and boxes at 2-4.5 m (camera at the origin, x forward)
DepthImage SyntheticFrame() {
  const std::vector<Eigen::AlignedBox3d> boxes = {
      {Eigen::Vector3d(2.0, -1.5, -1.0), Eigen::Vector3d(2.6, -0.8, 1.0)},
      {Eigen::Vector3d(3.0, 0.5, -1.0), Eigen::Vector3d(3.5, 1.5, 0.6)},
      {Eigen::Vector3d(4.0, -0.4, -1.0), Eigen::Vector3d(4.5, 0.3, 1.5)},
      {Eigen::Vector3d(5.5, -20.0, -20.0), Eigen::Vector3d(6.0, 20.0, 20.0)},  // wall
      {Eigen::Vector3d(-20.0, -20.0, -1.3), Eigen::Vector3d(20.0, 20.0, -1.0)}, // floor
  };
  return testing::RenderAxisBoxes(boxes, Eigen::Isometry3d::Identity(), 320, 240, core::DegToRad(87.0));
}

// one frame into an empty 64^3 map plus the EDF update (the paper's "map building")
void BM_InsertFrameAndEdfIntoEmptyMap(benchmark::State& state) {
  const DepthImage img = SyntheticFrame();
  LocalMap map{MapParams()};
  map.Recenter({0.0, 0.0, 0.0});
  for (auto _ : state) {
    state.PauseTiming();
    map.Clear();
    state.ResumeTiming();
    map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
    map.UpdateDistanceField();
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_InsertFrameAndEdfIntoEmptyMap)->Unit(benchmark::kMillisecond);

// steady flight: the map recentres on a moving camera each frame (0.1 m per
// frame), with the default parameters (range 0) or exact free space and every
// pixel back-projected (range 1)
void BM_InsertFrameAndEdfMoving(benchmark::State& state) {
  const DepthImage img = SyntheticFrame();
  MapParams params;
  if (state.range(0) == 1) {
    params.pixel_stride = 1;
    params.ray_merge_range_m = 0.0;
  }
  LocalMap map{params};
  double x = 0.0;
  for (auto _ : state) {
    x += 0.1;
    if (x > 50.0) x = 0.0;
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.translation() = Eigen::Vector3d(x, 0.0, 0.0);
    map.Recenter(T_WC.translation());
    map.InsertDepth(img, T_WC, {});
    map.UpdateDistanceField();
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_InsertFrameAndEdfMoving)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

void BM_InsertFrameOnly(benchmark::State& state) {
  const DepthImage img = SyntheticFrame();
  LocalMap map{MapParams()};
  map.Recenter({0.0, 0.0, 0.0});
  for (auto _ : state) {
    map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_InsertFrameOnly)->Unit(benchmark::kMillisecond);

// InsertDepth alone by free-space rule: map.free_space rays (projective:0,
// the default) or projective (projective:1); counter projected_voxels
void BM_InsertFrameFreeSpace(benchmark::State& state) {
  const DepthImage img = SyntheticFrame();
  MapParams params;
  params.free_space = state.range(0) == 1 ? asaa::core::FreeSpace::kProjective : asaa::core::FreeSpace::kRays;
  LocalMap map{params};
  map.Recenter({0.0, 0.0, 0.0});
  for (auto _ : state) {
    map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
    benchmark::ClobberMemory();
  }
  state.counters["projected_voxels"] = static_cast<double>(map.LastProjectedVoxels());
  state.counters["end_voxels"] = static_cast<double>(map.LastInsertedEnds());
}
BENCHMARK(BM_InsertFrameFreeSpace)->ArgName("projective")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// full EDF recompute over the 64^3 map holding the frame
void BM_EdfFullRecompute(benchmark::State& state) {
  const DepthImage img = SyntheticFrame();
  LocalMap map{MapParams()};
  map.Recenter({0.0, 0.0, 0.0});
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  for (auto _ : state) {
    map.RecomputeDistanceField();
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_EdfFullRecompute)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace asaa::core
