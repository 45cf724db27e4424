#include "core/units.hpp"
#include "sim/sensors/detector_model.hpp"

#include <cmath>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/sim/sim_test_util.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::sim {
namespace {

using testing::kPi;

const core::CameraIntrinsics kK = core::CameraIntrinsics::FromFov(320, 240, core::DegToRad(80.0));

WorldConfig Empty() {
  WorldConfig w = testing::TestWorld();
  w.objects.clear();
  return w;
}

PedestrianState PedAt(int id, double x, double y, double phase) {
  PedestrianState p;
  p.id = id;
  p.p_W = {x, y};
  p.v_W = {0.0, 1.0};  // walking across: seen from the side... of the legs, front of torso
  p.gait_phase = phase;
  return p;
}

Eigen::Isometry3d Camera() {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  return T;
}

TEST(DetectorModel, BoxesContainTheProjectedPedestrian) {
  DetectorParams p;
  p.jitter_px = 0.0;
  p.miss_prob_near = p.miss_prob_per_m = p.occlusion_miss_gain = p.false_positive_rate = 0.0;
  DetectorModel det(p, kK);
  const WorldConfig world = Empty();
  Renderer r(world, kK.width, kK.height, 1);
  std::mt19937_64 rng(3);
  // the nearest and the farthest alone under the sanitizers (analytic rays are slow there)
  const std::vector<double> xs =
      asaa::testing::kSanitized ? std::vector<double>{2.5, 9.0} : std::vector<double>{2.5, 4.0, 6.0, 9.0};
  for (double x : xs) {
    const std::vector<PedestrianState> peds = {PedAt(4, x, 0.4, 0.7), PedAt(9, x + 1.0, -1.5, 2.0)};
    r.SetPedestrians(peds);
    DepthIdFrame f;
    r.RenderDepthId(Camera(), kK, &f);
    const auto boxes = det.Detect(f, &rng, &peds);
    ASSERT_EQ(boxes.size(), 2u) << x;
    std::vector<testing::Hit> hits;
    testing::CastFrame(world, peds, Camera(), kK, &hits);
    for (size_t k = 0; k < peds.size(); ++k) {
      // analytic pixel extent of the pedestrian
      double u0 = 1e9, v0 = 1e9, u1 = -1e9, v1 = -1e9;
      for (size_t i = 0; i < hits.size(); ++i) {
        if (hits[i].instance != PedestrianInstance(peds[k].id)) continue;
        const double u = static_cast<double>(i % kK.width), v = static_cast<double>(i / kK.width);
        u0 = std::min(u0, u);
        v0 = std::min(v0, v);
        u1 = std::max(u1, u + 1);
        v1 = std::max(v1, v + 1);
      }
      ASSERT_LT(u0, u1);
      // boxes come in ascending instance order
      const core::BoundingBox& b = boxes[k];
      EXPECT_LE(b.u_min, u0 + 1.0) << x;
      EXPECT_LE(b.v_min, v0 + 1.0) << x;
      EXPECT_GE(b.u_max, u1 - 1.0) << x;
      EXPECT_GE(b.v_max, v1 - 1.0) << x;
      EXPECT_EQ(b.label, 0);
    }
  }
}

TEST(DetectorModel, MissesRiseWithDistanceAsConfigured) {
  DetectorParams p;
  p.false_positive_rate = 0.0;
  DetectorModel det(p, kK);
  const WorldConfig world = Empty();
  Renderer r(world, kK.width, kK.height, 1);
  std::mt19937_64 rng(11);
  double last_rate = 1.0;
  for (double x : {2.0, 5.0, 8.0}) {
    const std::vector<PedestrianState> peds = {PedAt(1, x, 0.0, 0.3)};
    r.SetPedestrians(peds);
    DepthIdFrame f;
    r.RenderDepthId(Camera(), kK, &f);
    const int trials = 4000;
    int hits = 0;
    for (int k = 0; k < trials; ++k) hits += static_cast<int>(det.Detect(f, &rng, &peds).size());
    const double rate = static_cast<double>(hits) / trials;
    const double expected_miss = p.miss_prob_near + p.miss_prob_per_m * (x - 0.0);
    EXPECT_NEAR(1.0 - rate, expected_miss, 0.04) << "x " << x;
    EXPECT_LT(rate, last_rate);
    last_rate = rate;
  }
}

TEST(DetectorModel, OcclusionRaisesMisses) {
  DetectorParams p;
  DetectorModel det(p, kK);
  EXPECT_GT(det.MissProbability(4.0, 0.6), det.MissProbability(4.0, 0.0));
  EXPECT_NEAR(det.MissProbability(4.0, 0.6) - det.MissProbability(4.0, 0.0), 0.3, 1e-12);
  // a pedestrian half behind a wall is missed more often than one in the open
  WorldConfig world = Empty();
  ObjectConfig wall;
  wall.type = ObjectType::kBox;
  wall.position = {4.0, 0.0, 0.5};
  wall.size = {0.2, 3.0, 1.0};
  world.objects.push_back(wall);
  Renderer r(world, kK.width, kK.height, 1);
  const std::vector<PedestrianState> peds = {PedAt(1, 5.0, 0.0, 0.3)};
  r.SetPedestrians(peds);
  DepthIdFrame f;
  r.RenderDepthId(Camera(), kK, &f);
  std::mt19937_64 rng(2);
  p.false_positive_rate = 0.0;
  DetectorModel det2(p, kK);
  int hits = 0;
  for (int k = 0; k < 3000; ++k) hits += static_cast<int>(det2.Detect(f, &rng, &peds).size());
  const double miss = 1.0 - hits / 3000.0;
  EXPECT_GT(miss, p.miss_prob_near + p.miss_prob_per_m * 5.0 + 0.1);
}

TEST(DetectorModel, FewPixelsNoBoxAndRareFalsePositives) {
  DetectorParams p;
  p.false_positive_rate = 0.05;
  DetectorModel det(p, kK);
  DepthIdFrame f;
  f.width = kK.width;
  f.height = kK.height;
  f.depth_m.assign(static_cast<size_t>(kK.width) * kK.height, 5.0f);
  f.instance.assign(f.depth_m.size(), StaticInstance(0));
  for (int i = 0; i < p.min_visible_px - 1; ++i) f.instance[static_cast<size_t>(i)] = PedestrianInstance(3);
  std::mt19937_64 rng(5);
  int fp = 0;
  for (int k = 0; k < 4000; ++k) {
    const auto boxes = det.Detect(f, &rng);
    ASSERT_LE(boxes.size(), 1u);
    fp += static_cast<int>(boxes.size());
    for (const auto& b : boxes) EXPECT_LT(b.score, 0.7);
  }
  EXPECT_NEAR(fp / 4000.0, 0.05, 0.015);
}

TEST(DetectorModel, CulledFramesGiveTheFullScenesBoxes) {
  // boxes from frames culled at CullDepth equal those from full frames bit
  // for bit, false positives (frequent here) included, and leave the random
  // stream where the full frames leave it (all 60 frames on the machine this
  // was written on; 3 allowed for llvmpipe's rare edge pixel, see DepthIdFrame)
  DetectorParams p;
  p.false_positive_rate = 0.3;
  DetectorModel det(p, kK);
  const WorldConfig world = testing::DeepWorld();
  Renderer r(world, kK.width, kK.height, 1);
  std::mt19937_64 rng_full(7), rng_culled(7);
  DepthIdFrame full, culled, lazy;
  int boxes = 0, full_renders = 0, frames = 0, differ = 0;
  for (int k = 0; k < 60; ++k) {
    const double t = 0.1 * k;
    const std::vector<PedestrianState> peds = testing::DeepCrowd(t);
    r.SetPedestrians(peds);
    Eigen::Isometry3d T_WC = Camera();
    T_WC.linear() = Eigen::AngleAxisd(0.5 * std::sin(0.3 * k), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    r.RenderDepthId(T_WC, kK, &full);
    r.RenderDepthId(T_WC, kK, &culled, DetectorModel::CullDepth(p, r.PedestrianBoundRadius()));
    const auto a = det.Detect(full, &rng_full, &peds);
    const auto b = det.Detect(culled, &rng_culled, &peds, [&]() -> const DepthIdFrame& {
      ++full_renders;
      r.RenderDepthId(T_WC, kK, &lazy);
      return lazy;
    });
    ++frames;
    boxes += static_cast<int>(a.size());
    if (!testing::SameBoxes(a, b) || rng_full() != rng_culled()) {
      ++differ;
      rng_culled = rng_full;  // go on from the same stream
    }
  }
  EXPECT_LE(differ, 3);
  EXPECT_GT(boxes, 100);
  EXPECT_GT(full_renders, 5);           // the false positives were placed on the full frame
  EXPECT_LT(full_renders, frames / 2);  // and only then
}

TEST(DetectorModel, ACulledFrameNeedsItsFullFrameAndACullBeyondRange) {
  DetectorParams p;
  p.false_positive_rate = 1.0;
  DetectorModel det(p, kK);
  Renderer r(testing::TestWorld(), kK.width, kK.height, 1);
  DepthIdFrame f;
  std::mt19937_64 rng(1);
  r.RenderDepthId(Camera(), kK, &f, 12.0);
  try {
    (void)det.Detect(f, &rng);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "detector: a culled frame needs its full frame for false positives");
  }
  r.RenderDepthId(Camera(), kK, &f, 9.5);
  try {
    (void)det.Detect(f, &rng);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "detector: the frame is culled at 9.500000 m, within detector.max_range_m (10.000000)");
  }
}

TEST(DetectorModel, ADepthOnlyFrameIsRejected) {
  DetectorModel det(DetectorParams{}, kK);
  DepthIdFrame f;
  f.width = kK.width;
  f.height = kK.height;
  f.depth_m.assign(static_cast<size_t>(kK.width) * kK.height, 5.0f);  // no instance ids
  std::mt19937_64 rng(1);
  try {
    (void)det.Detect(f, &rng);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("no instance image"));
  }
}

}  // namespace
}  // namespace asaa::sim
