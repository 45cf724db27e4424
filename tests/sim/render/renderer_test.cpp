#include "core/units.hpp"
#include "sim/render/renderer.hpp"

#include <cmath>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "sim/sensors/sensors.hpp"
#include "tests/sim/sim_test_util.hpp"

namespace asaa::sim {
namespace {

using testing::CastFrame;
using testing::Hit;
using testing::Interior;
using testing::kPi;

TEST(Renderer, DepthMatchesAnalyticRaysAcrossYawsAndHeadAngles) {
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  const auto K = core::CameraIntrinsics::FromFov(160, 120, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  r.SetPedestrians({});
  DepthIdFrame f;
  std::vector<Hit> hits;
  int checked_total = 0;
  for (double yaw : {0.0, 1.1, 2.5, -2.0}) {
    for (double head : {0.0, 0.7, -1.3}) {
      const QuadState q = testing::QuadAt({0.3, -0.2, 1.2}, yaw, head, vp);
      const Eigen::Isometry3d T_WC = CameraPoseFromQuad(q, vp);
      r.RenderDepthId(T_WC, K, &f);
      CastFrame(world, {}, T_WC, K, &hits);
      int checked = 0;
      for (int v = 0; v < K.height; ++v) {
        for (int u = 0; u < K.width; ++u) {
          const size_t i = static_cast<size_t>(v) * K.width + u;
          if (!Interior(hits, K.width, K.height, u, v)) continue;
          const Hit& h = hits[i];
          ASSERT_EQ(f.instance[i], h.instance) << "yaw " << yaw << " head " << head << " px " << u << "," << v;
          if (h.instance == kInstanceNone) {
            EXPECT_EQ(f.depth_m[i], 0.0f);
            continue;
          }
          if (h.t > 10.0) continue;
          ASSERT_NEAR(f.depth_m[i], h.t, 1e-3) << "yaw " << yaw << " head " << head << " px " << u << "," << v
                                               << " inst " << h.instance;
          ++checked;
        }
      }
      EXPECT_GT(checked, 2000);
      checked_total += checked;
    }
  }
  EXPECT_GT(checked_total, 40000);
}

TEST(Renderer, EveryObjectTypeIsSeenAndMeasured) {
  // the camera faces each object in turn: the checked pixels include all instances
  const WorldConfig world = testing::TestWorld();
  const auto K = core::CameraIntrinsics::FromFov(160, 120, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  DepthIdFrame f;
  std::vector<Hit> hits;
  for (size_t k = 0; k < world.objects.size(); ++k) {
    const Eigen::Vector3d c(0, 0, 1.0);
    const Eigen::Vector3d to = world.objects[k].position - c;
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.linear() = Eigen::AngleAxisd(std::atan2(to.y(), to.x()), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_WC.translation() = c;
    r.RenderDepthId(T_WC, K, &f);
    CastFrame(world, {}, T_WC, K, &hits);
    int n = 0;
    for (size_t i = 0; i < hits.size(); ++i) {
      if (hits[i].instance != StaticInstance(static_cast<int>(k))) continue;
      const int u = static_cast<int>(i % K.width), v = static_cast<int>(i / K.width);
      if (!Interior(hits, K.width, K.height, u, v)) continue;
      ASSERT_EQ(f.instance[i], hits[i].instance);
      ASSERT_NEAR(f.depth_m[i], hits[i].t, 1e-3) << "object " << k;
      ++n;
    }
    EXPECT_GT(n, 50) << "object " << k;
  }
}

TEST(Renderer, PedestrianSilhouetteIdsMatchAnalyticParts) {
  WorldConfig world = testing::TestWorld();
  world.objects.clear();
  const auto K = core::CameraIntrinsics::FromFov(320, 240, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  std::vector<PedestrianState> peds(3);
  peds[0].id = 7;
  peds[0].p_W = {3.0, 0.2};
  peds[0].v_W = {0.0, 1.0};
  peds[0].gait_phase = 1.2;
  peds[1].id = 12;
  peds[1].p_W = {5.0, -1.0};
  peds[1].v_W = {-1.0, 0.3};
  peds[1].gait_phase = -2.0;
  peds[1].radius_m = 0.3;
  peds[1].height_m = 1.9;
  peds[2].id = 0;
  peds[2].p_W = {7.5, 1.2};
  peds[2].v_W = {0.9, 0.9};
  peds[2].gait_phase = 0.4;
  r.SetPedestrians(peds);
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.3);
  DepthIdFrame f;
  r.RenderDepthId(T_WC, K, &f);
  std::vector<Hit> hits;
  CastFrame(world, peds, T_WC, K, &hits);
  std::array<int, 3> seen{0, 0, 0};
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const size_t i = static_cast<size_t>(v) * K.width + u;
      if (!Interior(hits, K.width, K.height, u, v)) continue;
      ASSERT_EQ(f.instance[i], hits[i].instance) << "px " << u << "," << v;
      if (IsPedestrianInstance(hits[i].instance)) {
        ASSERT_NEAR(f.depth_m[i], hits[i].t, 0.05);  // 12-gon parts
        for (size_t k = 0; k < peds.size(); ++k)
          if (hits[i].instance == PedestrianInstance(peds[k].id)) ++seen[k];
      }
    }
  }
  for (int s : seen) EXPECT_GT(s, 150);
}

TEST(Renderer, DepthOnlyPassGivesTheSameDepthWithoutIds) {
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  const auto K = core::CameraIntrinsics::FromFov(160, 120, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  std::vector<PedestrianState> peds(2);
  peds[0].id = 4;
  peds[0].p_W = {2.5, 0.3};
  peds[0].v_W = {0.0, 1.0};
  peds[1].id = 9;
  peds[1].p_W = {4.0, -0.8};
  peds[1].v_W = {-1.0, 0.2};
  r.SetPedestrians(peds);
  DepthIdFrame with_id, depth_only;
  // alternate the two passes, as the sensors do, so each follows the other
  for (double yaw : {0.0, 0.9, -2.2}) {
    const Eigen::Isometry3d T_WC = CameraPoseFromQuad(testing::QuadAt({0.2, 0.1, 1.2}, yaw, 0.0, vp), vp);
    r.RenderDepth(T_WC, K, &depth_only);
    r.RenderDepthId(T_WC, K, &with_id);
    EXPECT_TRUE(depth_only.instance.empty());
    ASSERT_EQ(with_id.instance.size(), with_id.depth_m.size());
    EXPECT_EQ(depth_only.width, K.width);
    EXPECT_EQ(depth_only.height, K.height);
    EXPECT_EQ(depth_only.depth_m, with_id.depth_m) << "yaw " << yaw;  // bit for bit
    int seen = 0;
    for (float z : depth_only.depth_m) seen += z > 0.0f;
    EXPECT_GT(seen, K.width * K.height / 4);
  }
}

TEST(Renderer, ColorPassIsLitAndRowZeroIsTheTop) {
  WorldConfig world = testing::TestWorld();
  const auto K = core::CameraIntrinsics::FromFov(64, 48, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  std::vector<uint8_t> rgb;
  r.RenderColor(T_WC, K, &rgb);
  ASSERT_EQ(rgb.size(), 64u * 48u * 3u);
  // top row: sky colour; bottom row: ground (darker, not sky)
  const auto sky = world.sky_color;
  EXPECT_NEAR(rgb[0], std::lround(sky.x() * 255), 1);
  EXPECT_NEAR(rgb[2], std::lround(sky.z() * 255), 1);
  const size_t bottom = (47u * 64u + 32u) * 3u;
  EXPECT_LT(rgb[bottom + 2], rgb[2] - 40);
}

TEST(Renderer, SeveralRenderersCoexist) {
  const WorldConfig world = testing::TestWorld();
  const auto K = core::CameraIntrinsics::FromFov(64, 48, core::DegToRad(80.0));
  Renderer a(world, 64, 48, 1);
  Renderer b(world, 64, 48, 1);
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
  DepthIdFrame fa, fb, fa2;
  a.RenderDepthId(T_WC, K, &fa);
  b.RenderDepthId(T_WC, K, &fb);
  a.RenderDepthId(T_WC, K, &fa2);
  EXPECT_EQ(fa.depth_m, fb.depth_m);
  EXPECT_EQ(fa.instance, fb.instance);
  EXPECT_EQ(fa.depth_m, fa2.depth_m);
}

TEST(Renderer, RejectsMismatchedIntrinsics) {
  const WorldConfig world = testing::TestWorld();
  Renderer r(world, 64, 48, 1);
  const auto K = core::CameraIntrinsics::FromFov(80, 60, 1.0);
  DepthIdFrame f;
  EXPECT_THROW(r.RenderDepthId(Eigen::Isometry3d::Identity(), K, &f), std::invalid_argument);
}

long VmRssKb() {
  std::ifstream in("/proc/self/status");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("VmRSS:", 0) == 0) return std::stol(line.substr(6));
  }
  return -1;
}

TEST(Renderer, TenThousandFramesWithoutMemoryGrowth) {
  const WorldConfig world = testing::TestWorld();
  const auto K = core::CameraIntrinsics::FromFov(64, 48, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  std::vector<PedestrianState> peds(10);
  DepthIdFrame f;
  std::vector<uint8_t> rgb;
  long rss_warm = 0;
  for (int k = 0; k < 10000; ++k) {
    for (size_t j = 0; j < peds.size(); ++j) {
      peds[j].id = k / 100 + static_cast<int>(j);  // ids change, as on respawn
      peds[j].p_W = {3.0 + j * 0.7, std::sin(0.01 * k + j)};
      peds[j].v_W = {0.5, 0.5};
      peds[j].gait_phase = 0.1 * k;
    }
    const double yaw = 0.003 * k;
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.0);
    r.SetPedestrians(peds);
    r.RenderDepthId(T_WC, K, &f);
    if (k % 50 == 0) r.RenderColor(T_WC, K, &rgb);
    if (k == 1000) rss_warm = VmRssKb();
  }
  const long rss_end = VmRssKb();
  ASSERT_GT(rss_warm, 0);
  EXPECT_LT(rss_end - rss_warm, 2048) << "VmRSS grew from " << rss_warm << " kB to " << rss_end << " kB";
}

TEST(Renderer, DepthCullingChangesNoPixelWithinTheCullDepth) {
  // culled and full frames agree (depth and id) at every pixel within the
  // cull depth in either, but for llvmpipe's rare edge pixel (none here on
  // the machine this was written on; at most 1 in 10^4 allowed); elsewhere
  // both are sky or beyond it
  const WorldConfig world = testing::DeepWorld();
  const core::VehicleParams vp;
  const auto K = core::CameraIntrinsics::FromFov(160, 120, core::DegToRad(80.0));
  Renderer r(world, K.width, K.height, 1);
  DepthIdFrame full, culled;
  int exact = 0, changed = 0, edge = 0;
  for (int k = 0; k < 12; ++k) {
    const double t = 0.25 * k;
    r.SetPedestrians(testing::DeepCrowd(t));
    const QuadState q = testing::QuadAt({0.5 * k, 0.0, 1.2}, 0.0, 0.4 * std::sin(1.3 * k), vp);
    const Eigen::Isometry3d T_WC = CameraPoseFromQuad(q, vp);
    for (const double cull : {6.0, 10.0, 12.4}) {
      r.RenderDepthId(T_WC, K, &full);
      r.RenderDepthId(T_WC, K, &culled, cull);
      EXPECT_EQ(culled.cull_depth_m, cull);
      EXPECT_FALSE(std::isfinite(full.cull_depth_m));
      for (size_t i = 0; i < full.depth_m.size(); ++i) {
        const float a = full.depth_m[i], b = culled.depth_m[i];
        const bool within = (a > 0.0f && a <= cull) || (b > 0.0f && b <= cull);
        if (within) {
          ++exact;
          edge += a != b || full.instance[i] != culled.instance[i];
        } else {
          ASSERT_TRUE(a == 0.0f || a > cull) << a;
          ASSERT_TRUE(b == 0.0f || b > cull) << b;
          changed += a != b || full.instance[i] != culled.instance[i];
        }
      }
    }
    // the depth-only pass culls alike
    r.RenderDepth(T_WC, K, &culled, 10.0);
    for (size_t i = 0; i < full.depth_m.size(); ++i) {
      if (culled.depth_m[i] > 0.0f && culled.depth_m[i] <= 10.0f) {
        ++exact;
        edge += culled.depth_m[i] != full.depth_m[i];
      }
    }
  }
  EXPECT_GT(exact, 100000);
  EXPECT_LE(edge, exact / 10000);
  EXPECT_GT(changed, 1000);  // objects beyond the cull depth were dropped
  for (const double bad : {0.0, -1.0, std::nan("")}) {
    try {
      r.RenderDepthId(Eigen::Isometry3d::Identity(), K, &culled, bad);
      FAIL() << "no exception for " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_EQ(std::string(e.what()).rfind("renderer: cull_depth_m must be > 0 (infinity: none), got ", 0), 0u)
          << e.what();
    }
  }
}

}  // namespace
}  // namespace asaa::sim
