// Ring buffer, ray casting, exclusion boxes and queries of LocalMap.

#include <cmath>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/local_map.hpp"

namespace asaa::core {
namespace {

using ::testing::HasSubstr;

// a depth image with every pixel at depth_fn(u, v)
template <typename F>
DepthImage MakeDepth(int w, int h, double hfov_rad, F depth_fn) {
  DepthImage img;
  img.K = CameraIntrinsics::FromFov(w, h, hfov_rad);
  img.depth_m.resize(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) img.depth_m[static_cast<size_t>(v) * w + u] = static_cast<float>(depth_fn(u, v));
  return img;
}

std::vector<Eigen::Vector3i> Occupied(const LocalMap& map) {
  std::vector<Eigen::Vector3i> out;
  map.ForEachOccupied([&](const Eigen::Vector3d& c) { out.push_back(map.IndexOf(c)); });
  return out;
}

TEST(LocalMapTest, RecentringKeepsVoxelsThatStayAndClearsThoseThatEnter) {
  std::mt19937_64 rng(21);
  MapParams p;
  p.size_log2 = 4;
  p.resolution_m = 0.25;
  std::uniform_int_distribution<int> shift(-20, 20);
  std::uniform_real_distribution<double> lo(-2.0, 3.5);
  for (int trial = 0; trial < 100; ++trial) {
    LocalMap map(p);
    map.Recenter({-7.3 * trial, 3.1 * trial, -0.5 * trial});
    // random log-odds in the whole window, remembered by index
    std::map<std::tuple<int, int, int>, float> before;
    const int n = map.Size();
    const Eigen::Vector3i o0 = map.OriginIndex();
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3i i = o0 + Eigen::Vector3i(x, y, z);
          const bool occ = lo(rng) > 0.0;
          map.SetOccupied(map.CentreOf(i), occ);
          before[{i.x(), i.y(), i.z()}] = map.LogOdds(i);
        }
    // recentre by an integer voxel offset (large ones clear everything)
    const Eigen::Vector3i d(shift(rng), shift(rng), shift(rng));
    const Eigen::Vector3d centre = map.CentreOf(o0 + Eigen::Vector3i::Constant(n / 2) + d);
    map.Recenter(centre);
    ASSERT_EQ(map.OriginIndex(), o0 + d);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3i i = map.OriginIndex() + Eigen::Vector3i(x, y, z);
          const auto it = before.find({i.x(), i.y(), i.z()});
          if (it != before.end()) {
            ASSERT_EQ(map.LogOdds(i), it->second) << i.transpose();
          } else {
            ASSERT_EQ(map.LogOdds(i), 0.f) << i.transpose();  // entered: unknown
          }
        }
  }
}

TEST(LocalMapTest, RecenterPutsThePointInTheCentreBlock) {
  MapParams p;
  LocalMap map(p);
  const Eigen::Vector3d q(-4.01, 7.3, 0.5);
  map.Recenter(q);
  EXPECT_EQ(map.IndexOf(q) - map.OriginIndex(), Eigen::Vector3i::Constant(map.Size() / 2));
  EXPECT_TRUE(map.Contains(q));
  EXPECT_TRUE(map.Contains(q + Eigen::Vector3d::Constant(3.7)));
  EXPECT_FALSE(map.Contains(q + Eigen::Vector3d(4.0, 0.0, 0.0)));
  EXPECT_FALSE(map.Contains(q - Eigen::Vector3d(0.0, 0.0, 3.98)));
}

TEST(LocalMapTest, RayFreesTheVoxelsBeforeTheHitAndMarksTheHit) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({1.0, 0.0, 0.0});
  const DepthImage img = MakeDepth(64, 48, 1.2, [](int, int) { return 2.0; });
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  map.InsertDepth(img, T_WC, {});
  // along the optical axis: free from the camera to just before the wall, hit at 2.0 m
  for (double x = 0.05; x < 1.90; x += 0.04) {
    const Eigen::Vector3d q(x, 0.02, 0.03);
    EXPECT_LT(map.LogOdds(map.IndexOf(q)), 0.f) << x;
    EXPECT_FALSE(map.IsOccupied(q)) << x;
  }
  EXPECT_TRUE(map.IsOccupied({2.0, 0.02, 0.03}));
  EXPECT_FLOAT_EQ(map.LogOdds(map.IndexOf({2.0, 0.02, 0.03})), static_cast<float>(p.log_odds_hit));
  // behind the wall: unknown
  EXPECT_EQ(map.LogOdds(map.IndexOf({2.3, 0.02, 0.03})), 0.f);
  // a second identical frame accumulates once per voxel
  map.InsertDepth(img, T_WC, {});
  EXPECT_FLOAT_EQ(map.LogOdds(map.IndexOf({2.0, 0.02, 0.03})), static_cast<float>(2 * p.log_odds_hit));
  EXPECT_FLOAT_EQ(map.LogOdds(map.IndexOf({1.0, 0.02, 0.03})), static_cast<float>(2 * p.log_odds_miss));
}

TEST(LocalMapTest, WallInFrontOfTheCameraGivesOccupiedVoxelsAtItsDepth) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({2.0, 0.0, 0.0});
  const double wall_x = 3.05;
  const DepthImage img = MakeDepth(320, 240, 1.5, [&](int, int) { return wall_x; });
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  const auto occ = Occupied(map);
  const int wall_i = static_cast<int>(std::floor(wall_x / p.resolution_m));
  ASSERT_GT(occ.size(), 300u);
  for (const auto& i : occ) ASSERT_EQ(i.x(), wall_i) << i.transpose();
  // the wall spans the field of view: |y| up to wall_x * tan(hfov / 2)
  int max_y = 0;
  for (const auto& i : occ) max_y = std::max(max_y, std::abs(i.y()));
  EXPECT_NEAR(max_y * p.resolution_m, wall_x * std::tan(0.75), 2 * p.resolution_m);
  map.UpdateDistanceField();
  double d = 0.0;
  ASSERT_TRUE(map.Distance({wall_x - 0.5, 0.0, 0.0}, &d));
  EXPECT_NEAR(d, 0.48, 1e-9);  // 4 voxels in front of the wall voxel
}

TEST(LocalMapTest, RayBeyondMaxRangeMarksFreeOnly) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({3.0, 0.0, 0.0});  // covers x in [-0.84, 6.84)
  const DepthImage img = MakeDepth(64, 48, 1.2, [](int, int) { return 7.0; });
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_TRUE(Occupied(map).empty());
  EXPECT_LT(map.LogOdds(map.IndexOf({4.9, 0.0, 0.0})), 0.f);
  EXPECT_LT(map.LogOdds(map.IndexOf({2.0, 0.0, 0.0})), 0.f);
  EXPECT_EQ(map.LogOdds(map.IndexOf({5.3, 0.0, 0.0})), 0.f);
}

TEST(LocalMapTest, NoDepthAndTooCloseAreIgnored) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});
  const DepthImage img = MakeDepth(32, 24, 1.2, [](int u, int) {
    return u < 10 ? std::nan("") : (u < 20 ? 0.0 : 0.1);
  });
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  const Eigen::Vector3i o = map.OriginIndex();
  for (int z = 0; z < map.Size(); ++z)
    for (int y = 0; y < map.Size(); ++y)
      for (int x = 0; x < map.Size(); ++x) ASSERT_EQ(map.LogOdds(o + Eigen::Vector3i(x, y, z)), 0.f);
}

TEST(LocalMapTest, PedestrianPointsAreNotInsertedAndItsBoxIsFree) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({2.0, 0.0, 0.0});
  // a pedestrian at 2 m covering the image centre, a wall at 3.5 m elsewhere
  const DepthImage img = MakeDepth(160, 120, 1.5, [](int u, int v) {
    return (std::abs(u - 80) < 12 && std::abs(v - 60) < 40) ? 2.0 : 3.5;
  });
  const Eigen::AlignedBox3d box(Eigen::Vector3d(1.7, -0.3, -1.2), Eigen::Vector3d(2.3, 0.3, 1.2));
  // an obstacle left over inside the box from earlier frames
  map.SetOccupied({2.1, 0.1, 0.0}, true);
  ASSERT_TRUE(map.IsOccupied({2.1, 0.1, 0.0}));
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {box});
  const auto occ = Occupied(map);
  ASSERT_FALSE(occ.empty());
  for (const auto& i : occ) ASSERT_FALSE(box.contains(map.CentreOf(i))) << i.transpose();
  for (const auto& i : occ) ASSERT_EQ(i.x(), static_cast<int>(std::floor(3.5 / p.resolution_m))) << i.transpose();
  EXPECT_FALSE(map.IsOccupied({2.1, 0.1, 0.0}));
  EXPECT_LT(map.LogOdds(map.IndexOf({2.1, 0.1, 0.0})), 0.f);
  EXPECT_LT(map.LogOdds(map.IndexOf({2.0, 0.0, 0.5})), 0.f);
  // the wall around the pedestrian is there
  EXPECT_TRUE(map.IsOccupied({3.5, 2.0, 0.0}));
  // without the box the pedestrian would be inserted
  LocalMap plain(p);
  plain.Recenter({2.0, 0.0, 0.0});
  plain.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_TRUE(plain.IsOccupied({2.0, 0.0, 0.0}));
}

TEST(LocalMapTest, RotatedAndTranslatedCameraHitsWhereTheGeometrySays) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});
  // camera at (0.5, -0.5, 1.0) looking along +y of W (yaw +90 deg)
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_WC.translation() = Eigen::Vector3d(0.5, -0.5, 1.0);
  const DepthImage img = MakeDepth(64, 48, 1.0, [](int, int) { return 2.5; });
  map.InsertDepth(img, T_WC, {});
  const auto occ = Occupied(map);
  ASSERT_FALSE(occ.empty());
  for (const auto& i : occ) ASSERT_EQ(i.y(), static_cast<int>(std::floor(2.0 / p.resolution_m))) << i.transpose();
  EXPECT_TRUE(map.IsOccupied({0.5, 2.0, 1.0}));
}

TEST(LocalMapTest, OneFrameMarksExactlyTheEndpointVoxelsOccupied) {
  // random depths: many distinct end voxels (the endpoint hash grows)
  std::mt19937_64 rng(22);
  std::uniform_real_distribution<double> dep(0.1, 7.0);
  std::vector<double> depths(320 * 240);
  for (auto& d : depths) d = dep(rng);
  const DepthImage img = MakeDepth(320, 240, 1.5, [&](int u, int v) { return depths[v * 320 + u]; });
  MapParams p;
  LocalMap map(p);
  map.Recenter({1.5, 0.3, -0.2});
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d(0.2, -0.5, 1.0).normalized()).toRotationMatrix();
  T_WC.translation() = Eigen::Vector3d(0.1, -0.2, 0.3);
  map.InsertDepth(img, T_WC, {});
  // the expected hits, computed independently
  std::set<std::tuple<int, int, int>> hits;
  for (int v = 0; v < 240; ++v)
    for (int u = 0; u < 320; ++u) {
      const Eigen::Vector3d p_C = img.K.BackProject(u + 0.5, v + 0.5, img.At(u, v));
      const double r = p_C.norm();
      if (r < p.min_range_m || r > p.max_range_m) continue;
      const Eigen::Vector3i i = map.IndexOf(T_WC * p_C);
      if (map.ContainsIndex(i)) hits.insert({i.x(), i.y(), i.z()});
    }
  ASSERT_GT(hits.size(), 20000u);
  std::set<std::tuple<int, int, int>> occ;
  for (const auto& i : Occupied(map)) occ.insert({i.x(), i.y(), i.z()});
  EXPECT_EQ(occ, hits);
  for (const auto& h : hits)
    ASSERT_FLOAT_EQ(map.LogOdds({std::get<0>(h), std::get<1>(h), std::get<2>(h)}), static_cast<float>(p.log_odds_hit));
}

TEST(LocalMapTest, CameraOutsideTheMapStillMapsWhatItSees) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});  // covers [-3.84, 3.84)
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(-4.5, 0.05, 0.05);
  const DepthImage img = MakeDepth(32, 24, 0.5, [](int, int) { return 4.9; });  // wall at x = 0.4
  map.InsertDepth(img, T_WC, {});
  EXPECT_TRUE(map.IsOccupied({0.4, 0.05, 0.05}));
  EXPECT_LT(map.LogOdds(map.IndexOf({-3.8, 0.05, 0.05})), 0.f);
  EXPECT_LT(map.LogOdds(map.IndexOf({0.2, 0.05, 0.05})), 0.f);
  EXPECT_EQ(map.LogOdds(map.IndexOf({0.6, 0.05, 0.05})), 0.f);
}

TEST(LocalMapTest, ExclusionBoxesAreCentredOnThePredictedObstacles) {
  MapParams p;
  ObstaclePrediction o;
  o.stamp_s = 1.0;
  o.p_W = Eigen::Vector3d(1.0, 2.0, 0.9);
  o.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  const auto boxes = ExclusionBoxes({o}, 1.5, p);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_TRUE(boxes[0].min().isApprox(Eigen::Vector3d(1.2, 1.7, -0.3)));
  EXPECT_TRUE(boxes[0].max().isApprox(Eigen::Vector3d(1.8, 2.3, 2.1)));
}

TEST(LocalMapTest, OutsideTheMapDistanceReturnsFalse) {
  MapParams p;
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});
  map.UpdateDistanceField();
  double d = -1.0;
  EXPECT_TRUE(map.Distance({0.0, 0.0, 0.0}, &d));
  EXPECT_DOUBLE_EQ(d, p.truncation_m);  // empty map: everything at the cap
  d = -1.0;
  EXPECT_FALSE(map.Distance({4.0, 0.0, 0.0}, &d));
  EXPECT_FALSE(map.Distance({0.0, -3.9, 0.0}, &d));
  EXPECT_DOUBLE_EQ(d, -1.0);
  EXPECT_FALSE(map.IsOccupied({100.0, 0.0, 0.0}));
  map.SetOccupied({100.0, 0.0, 0.0}, true);  // ignored
  EXPECT_TRUE(Occupied(map).empty());
}

TEST(LocalMapTest, ClearForgetsEverything) {
  MapParams p;
  LocalMap map(p);
  map.SetOccupied({0.3, 0.3, 0.3}, true);
  map.UpdateDistanceField();
  double d = 0.0;
  ASSERT_TRUE(map.Distance({0.3, 0.3, 0.3}, &d));
  EXPECT_DOUBLE_EQ(d, 0.0);
  map.Clear();
  EXPECT_TRUE(Occupied(map).empty());
  ASSERT_TRUE(map.Distance({0.3, 0.3, 0.3}, &d));
  EXPECT_DOUBLE_EQ(d, p.truncation_m);
}

TEST(LocalMapTest, BadParametersThrow) {
  MapParams p;
  p.size_log2 = 12;
  try {
    LocalMap map(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("map.size_log2"));
  }
  p = MapParams();
  p.resolution_m = 0.0;
  EXPECT_THROW(LocalMap{p}, std::invalid_argument);
  LocalMap map{MapParams()};
  DepthImage bad;
  bad.K = CameraIntrinsics::FromFov(10, 10, 1.0);
  bad.depth_m.resize(3);
  try {
    map.InsertDepth(bad, Eigen::Isometry3d::Identity(), {});
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("expected width x height = 100"));
  }
}

}  // namespace
}  // namespace asaa::core
