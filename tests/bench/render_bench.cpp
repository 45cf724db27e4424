// Rendering and sensor-model benchmarks: the depth+id pass at 320x240 and
// 640x480 on one llvmpipe thread, the depth-only pass, the sgbm stereo mode,
// the depth model and the detector.
// Scene: the geometry of worlds/street.yaml (rebuilt here) plus 30 pedestrians.

#include <cmath>
#include <cstdlib>
#include <limits>
#include <random>

#include <benchmark/benchmark.h>

#include "sim/sensors/depth_model.hpp"
#include "sim/sensors/detector_model.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/sensors/stereo_matcher.hpp"
#include "core/units.hpp"

namespace {

using namespace asaa::sim;
using ::asaa::core::kPi;

WorldConfig Street() {
  WorldConfig w;
  w.name = "street";
  w.bounds.min = {-5.0, -7.0};
  w.bounds.max = {55.0, 7.0};
  const double heights[5] = {6.0, 4.5, 7.5, 5.0, 6.5};
  for (int side = -1; side <= 1; side += 2) {
    for (int i = 0; i < 5; ++i) {
      ObjectConfig b;
      b.type = asaa::sim::ObjectType::kBox;
      const double hgt = heights[(i + (side > 0 ? 2 : 0)) % 5];
      b.position = {5.0 + 10.0 * i, side * 4.25, 0.5 * hgt};
      b.size = {10.0, 0.5, hgt};
      b.texture = 1 + i;
      w.objects.push_back(b);
    }
  }
  for (int i = 0; i < 6; ++i) {
    for (int side = -1; side <= 1; side += 2) {
      ObjectConfig c;
      c.type = asaa::sim::ObjectType::kCylinder;
      c.position = {6.0 + 8.0 * i, side * 3.4, 1.75};
      c.radius = 0.06;
      c.height = 3.5;
      w.objects.push_back(c);
    }
  }
  const double bench_x[4] = {10, 26, 34, 42}, bench_y[4] = {-3.45, 3.45, -3.45, 3.45};
  for (int i = 0; i < 4; ++i) {
    ObjectConfig b;
    b.type = asaa::sim::ObjectType::kBox;
    b.position = {bench_x[i], bench_y[i], 0.225};
    b.size = {1.6, 0.5, 0.45};
    b.texture = 6;
    w.objects.push_back(b);
  }
  const double tree_x[5] = {9, 18, 27, 36, 44}, tree_y[5] = {3, -3, -3, 3, -3};
  for (int i = 0; i < 5; ++i) {
    ObjectConfig t;
    t.type = asaa::sim::ObjectType::kCylinder;
    t.position = {tree_x[i], tree_y[i], 1.25};
    t.radius = 0.15;
    t.height = 2.5;
    t.texture = 7;
    w.objects.push_back(t);
    t.position.z() = 3.25;
    t.radius = 0.8;
    t.height = 1.5;
    t.texture = 8;
    w.objects.push_back(t);
  }
  const double pl_x[3] = {16, 31, 40}, pl_y[3] = {0.4, -0.5, 1.0};
  for (int i = 0; i < 3; ++i) {
    ObjectConfig p;
    p.type = asaa::sim::ObjectType::kCylinder;
    p.position = {pl_x[i], pl_y[i], 0.4};
    p.radius = 0.45;
    p.height = 0.8;
    p.texture = 9;
    w.objects.push_back(p);
  }
  return w;
}

std::vector<PedestrianState> Crowd(int n, double t) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> x(2.0, 50.0), y(-3.0, 3.0);
  std::vector<PedestrianState> peds(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    auto& p = peds[static_cast<size_t>(i)];
    p.id = i;
    p.v_W = {i % 2 ? 1.0 : -1.0, 0.1};
    p.p_W = Eigen::Vector2d(x(rng), y(rng)) + t * p.v_W;
    p.gait_phase = 6.0 * t + i;
  }
  return peds;
}

Eigen::Isometry3d Camera(int k) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.6 * std::sin(0.05 * k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(0.5 + 0.01 * (k % 1000), 0.0, 1.5);
  return T;
}

void BM_DepthIdPass(benchmark::State& state) {
  const int w = static_cast<int>(state.range(0)), h = static_cast<int>(state.range(1));
  const WorldConfig world = Street();
  Renderer r(world, w, h, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(w, h, asaa::core::DegToRad(80.0));
  DepthIdFrame f;
  int k = 0;
  for (auto _ : state) {
    r.SetPedestrians(Crowd(30, 0.033 * k));
    r.RenderDepthId(Camera(k), K, &f);
    benchmark::DoNotOptimize(f.depth_m.data());
    ++k;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
  state.counters["static_tris"] = r.StaticTriangles();
}
BENCHMARK(BM_DepthIdPass)->Args({320, 240})->Args({640, 480})->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

// the depth-only pass the sensors use at captures the detector skips; cull:1
// skips the objects beyond the depth model's range as the sensors do
// (camera.range_cull, the same images)
void BM_DepthPass(benchmark::State& state) {
  const WorldConfig world = Street();
  Renderer r(world, 320, 240, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(320, 240, asaa::core::DegToRad(80.0));
  const bool cull = state.range(0) != 0;
  DepthIdFrame f;
  int k = 0;
  for (auto _ : state) {
    r.SetPedestrians(Crowd(30, 0.033 * k));
    r.RenderDepth(Camera(k), K, &f,
                  cull ? CaptureCullDepth(SensorParams{}, false, r.PedestrianBoundRadius())
                       : std::numeric_limits<double>::infinity());
    benchmark::DoNotOptimize(f.depth_m.data());
    ++k;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_DepthPass)->ArgName("cull")->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_StereoSgbm(benchmark::State& state) {
  const int w = 320, h = 240;
  const WorldConfig world = Street();
  Renderer r(world, w, h, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(w, h, asaa::core::DegToRad(80.0));
  StereoParams sp;
  sp.mode = asaa::sim::StereoMode::kSgbm;
  StereoMatcher m(sp, K);
  std::vector<uint8_t> left, right;
  std::vector<float> depth;
  int k = 0;
  for (auto _ : state) {
    r.SetPedestrians(Crowd(30, 0.033 * k));
    r.RenderColor(Camera(k), K, &left);
    r.RenderColor(RightCameraPose(Camera(k), sp.baseline_m), K, &right);
    m.Compute(left, right, &depth);
    benchmark::DoNotOptimize(depth.data());
    ++k;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_StereoSgbm)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_ColorPass(benchmark::State& state) {
  const WorldConfig world = Street();
  Renderer r(world, 320, 240, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(320, 240, asaa::core::DegToRad(80.0));
  std::vector<uint8_t> rgb;
  int k = 0;
  for (auto _ : state) {
    r.SetPedestrians(Crowd(30, 0.033 * k));
    r.RenderColor(Camera(k), K, &rgb);
    ++k;
  }
  state.counters["fps"] = benchmark::Counter(static_cast<double>(state.iterations()), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_ColorPass)->Unit(benchmark::kMillisecond)->MeasureProcessCPUTime()->UseRealTime();

void BM_DepthModelAndDetector(benchmark::State& state) {
  const WorldConfig world = Street();
  Renderer r(world, 320, 240, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(320, 240, asaa::core::DegToRad(80.0));
  DepthIdFrame f;
  const auto peds = Crowd(30, 0.0);
  r.SetPedestrians(peds);
  r.RenderDepthId(Camera(0), K, &f);
  DepthModel dm(StereoParams{}, K);
  DetectorModel det(DetectorParams{}, K);
  std::mt19937_64 rng(3);
  std::vector<float> out;
  for (auto _ : state) {
    dm.Apply(f, 1.0, &rng, &out);
    auto boxes = det.Detect(f, &rng, &peds);
    benchmark::DoNotOptimize(boxes.data());
  }
}
BENCHMARK(BM_DepthModelAndDetector)->Unit(benchmark::kMillisecond);

// the depth model alone, at rest (arg 0) and turning at 1 rad/s (arg 1)
void BM_DepthModel(benchmark::State& state) {
  const WorldConfig world = Street();
  Renderer r(world, 320, 240, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(320, 240, asaa::core::DegToRad(80.0));
  DepthIdFrame f;
  r.SetPedestrians(Crowd(30, 0.0));
  r.RenderDepthId(Camera(0), K, &f);
  DepthModel dm(StereoParams{}, K);
  std::mt19937_64 rng(3);
  std::vector<float> out;
  const double omega = static_cast<double>(state.range(0));
  for (auto _ : state) {
    dm.Apply(f, omega, &rng, &out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_DepthModel)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_Detector(benchmark::State& state) {
  const WorldConfig world = Street();
  Renderer r(world, 320, 240, 1);
  const auto K = asaa::core::CameraIntrinsics::FromFov(320, 240, asaa::core::DegToRad(80.0));
  DepthIdFrame f;
  const auto peds = Crowd(30, 0.0);
  r.SetPedestrians(peds);
  r.RenderDepthId(Camera(0), K, &f);
  DetectorModel det(DetectorParams{}, K);
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    auto boxes = det.Detect(f, &rng, &peds);
    benchmark::DoNotOptimize(boxes.data());
  }
}
BENCHMARK(BM_Detector)->Unit(benchmark::kMicrosecond);

}  // namespace
