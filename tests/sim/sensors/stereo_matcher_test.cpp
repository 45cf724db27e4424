#include "sim/sensors/stereo_matcher.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

#include "sim/render/renderer.hpp"
#include "core/units.hpp"

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;

TEST(StereoMatcher, TexturedWallAt3mWithin5Percent) {
  WorldConfig world;
  world.name = "wall";
  world.bounds.min = {-20, -20};
  world.bounds.max = {20, 20};
  ObjectConfig wall;
  wall.type = ObjectType::kBox;
  wall.position = {3.0 + 0.1, 0.0, 2.0};  // front face at x = 3 m
  wall.size = {0.2, 12.0, 4.0};
  wall.color = {0.7, 0.6, 0.5};
  wall.texture = 3;
  world.objects.push_back(wall);
  const auto K = core::CameraIntrinsics::FromFov(320, 240, core::DegToRad(80.0));
  StereoParams p;
  p.mode = StereoMode::kSgbm;
  Renderer r(world, K.width, K.height, 1);
  StereoMatcher m(p, K);
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.5);
  std::vector<uint8_t> left, right;
  r.RenderColor(T_WC, K, &left);
  r.RenderColor(RightCameraPose(T_WC, p.baseline_m), K, &right);
  std::vector<float> depth;
  m.Compute(left, right, &depth);
  ASSERT_EQ(depth.size(), static_cast<size_t>(K.width) * K.height);
  // the central region, right of the matcher's invalid left band
  int valid = 0, good = 0, total = 0;
  std::vector<double> vals;
  for (int v = 40; v < 200; ++v) {
    for (int u = m.NumDisparities() + 10; u < K.width - 10; ++u) {
      ++total;
      const double z = depth[static_cast<size_t>(v) * K.width + u];
      if (!(z > 0)) continue;
      ++valid;
      vals.push_back(z);
      if (std::abs(z - 3.0) < 0.05 * 3.0) ++good;
    }
  }
  EXPECT_GT(valid, total * 8 / 10);
  EXPECT_GT(good, valid * 95 / 100);
  std::nth_element(vals.begin(), vals.begin() + static_cast<std::ptrdiff_t>(vals.size() / 2), vals.end());
  EXPECT_NEAR(vals[vals.size() / 2], 3.0, 0.05 * 3.0);
}

}  // namespace
}  // namespace asaa::sim
