// Ring buffer, ray casting, exclusion boxes and queries of LocalMap.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <tuple>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/units.hpp"
#include "core/map/local_map.hpp"
#include "tests/core/map/box_scene.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::core {
namespace {

using ::testing::HasSubstr;

using testing::MakeDepth;

std::vector<Eigen::Vector3i> Occupied(const LocalMap& map) {
  std::vector<Eigen::Vector3i> out;
  map.ForEachOccupied([&](const Eigen::Vector3d& c) { out.push_back(map.IndexOf(c)); });
  return out;
}



// per voxel of the map: unknown 0, free -1, occupied +1
std::map<std::tuple<int, int, int>, int> States(const LocalMap& map) {
  std::map<std::tuple<int, int, int>, int> out;
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    const float l = map.LogOdds(i);
    if (l != 0.f) out[{i.x(), i.y(), i.z()}] = l > static_cast<float>(map.Params().occupied_threshold) ? 1 : -1;
  });
  return out;
}

struct StateDiff {
  int free_a = 0, free_b = 0, occ_a = 0, occ_b = 0;  // counts in a and b
  int free_only_a = 0, free_only_b = 0, occ_only_a = 0, occ_only_b = 0;
};

StateDiff Compare(const LocalMap& a, const LocalMap& b) {
  const auto sa = States(a), sb = States(b);
  StateDiff d;
  auto state = [](const std::map<std::tuple<int, int, int>, int>& m, const std::tuple<int, int, int>& k) {
    const auto it = m.find(k);
    return it == m.end() ? 0 : it->second;
  };
  for (const auto& [k, v] : sa) {
    (v > 0 ? d.occ_a : d.free_a)++;
    if (state(sb, k) != v) (v > 0 ? d.occ_only_a : d.free_only_a)++;
  }
  for (const auto& [k, v] : sb) {
    (v > 0 ? d.occ_b : d.free_b)++;
    if (state(sa, k) != v) (v > 0 ? d.occ_only_b : d.free_only_b)++;
  }
  return d;
}

// These tests check what one frame does to the voxels, so one hit marks a
// voxel occupied; the default's two hits are TheDefaultNeedsTwoHits.
MapParams OneHit() {
  MapParams p;
  p.occupied_threshold = 0.0;
  return p;
}

TEST(LocalMapTest, TheDefaultNeedsTwoHitsAsTheAuthorsIsOccupied) {
  MapParams p;
  EXPECT_EQ(p.occupied_threshold, p.log_odds_hit);
  LocalMap two(p), one(OneHit());
  for (LocalMap* m : {&two, &one}) m->Recenter({2.0, 0.0, 0.0});
  const DepthImage img = MakeDepth(320, 240, 1.5, [&](int, int) { return 3.05; });
  two.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  one.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  const auto after_one = Occupied(one);
  ASSERT_GT(after_one.size(), 300u);
  EXPECT_TRUE(Occupied(two).empty());  // one hit: d = hit, not above it
  two.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_EQ(Occupied(two), after_one);  // the second hit: the same voxels
}

TEST(LocalMapTest, RecentringKeepsVoxelsThatStayAndClearsThoseThatEnter) {
  std::mt19937_64 rng(21);
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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

// the voxels of a 3-D Bresenham line from voxel a to voxel b, in order: the
// integer line of the authors' ewok insertFreeBresenham3D, written out per
// driving axis as there
std::vector<Eigen::Vector3i> BresenhamLine(const Eigen::Vector3i& a, const Eigen::Vector3i& b) {
  std::vector<Eigen::Vector3i> out;
  Eigen::Vector3i p = a;
  const Eigen::Vector3i d = b - a;
  const Eigen::Vector3i step((d.x() < 0) ? -1 : 1, (d.y() < 0) ? -1 : 1, (d.z() < 0) ? -1 : 1);
  const int l = std::abs(d.x()), m = std::abs(d.y()), n = std::abs(d.z());
  // drive along axis `k` for `len` steps, the others (i, j) by their errors
  auto drive = [&](int k, int i, int j, int len, int li, int lj) {
    int ei = 2 * li - len, ej = 2 * lj - len;
    for (int s = 0; s < len; ++s) {
      out.push_back(p);
      if (ei > 0) {
        p[i] += step[i];
        ei -= 2 * len;
      }
      if (ej > 0) {
        p[j] += step[j];
        ej -= 2 * len;
      }
      ei += 2 * li;
      ej += 2 * lj;
      p[k] += step[k];
    }
  };
  if (l >= m && l >= n) {
    drive(0, 1, 2, l, m, n);
  } else if (m >= l && m >= n) {
    drive(1, 0, 2, m, l, n);
  } else {
    drive(2, 1, 0, n, m, l);
  }
  out.push_back(p);
  return out;
}

TEST(LocalMapTest, BresenhamRayFreesTheIntegerLineToTheCameraVoxel) {
  // one pixel on the optical axis: its point is p_WC + depth R_WC.col(0)
  // a 32^3 map (its every voxel is checked per ray, 200 rays): the end voxel
  // stays inside it at depths up to 1.7 m (1.8 m or more from its centre block)
  MapParams p = OneHit();
  p.size_log2 = 5;
  p.ray_merge_range_m = 0.0;
  p.ray_walk = RayWalk::kBresenham;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0), depth(0.3, 1.7);
  int longest = 0;
  bool map_contains_all_ends = true;
  for (int trial = 0; trial < 200; ++trial) {
    LocalMap map(p);
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.linear() = Eigen::Quaterniond(unit(rng), unit(rng), unit(rng), unit(rng)).normalized().toRotationMatrix();
    T_WC.translation() = Eigen::Vector3d(unit(rng), unit(rng), unit(rng));
    map.Recenter(T_WC.translation());
    const double x = depth(rng);
    const DepthImage img = MakeDepth(1, 1, 1.0, [&](int, int) { return x; });
    map.InsertDepth(img, T_WC, {});
    const Eigen::Vector3i end = map.IndexOf(T_WC.translation() + x * T_WC.linear().col(0));
    map_contains_all_ends = map_contains_all_ends && map.ContainsIndex(end);
    const std::vector<Eigen::Vector3i> line = BresenhamLine(end, map.IndexOf(T_WC.translation()));
    ASSERT_EQ(line.back(), map.IndexOf(T_WC.translation()));
    longest = std::max(longest, static_cast<int>(line.size()));
    std::set<std::tuple<int, int, int>> on_line;
    for (const auto& i : line) on_line.insert({i.x(), i.y(), i.z()});
    // exactly the line's voxels changed: the end one a hit, the others a miss
    testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
      const float l = map.LogOdds(i);
      const float want = i == end ? static_cast<float>(p.log_odds_hit)
                                  : (on_line.count({i.x(), i.y(), i.z()}) ? static_cast<float>(p.log_odds_miss) : 0.f);
      ASSERT_EQ(l, want) << "trial " << trial << " voxel " << i.transpose();
    });
  }
  ASSERT_TRUE(map_contains_all_ends);
  EXPECT_GT(longest, 11);  // rays across most of the map were walked
}

TEST(LocalMapTest, BresenhamAndDdaWalksGiveTheSameHitsAndNearlyTheSameFreeSpace) {
  MapParams p = OneHit();
  p.pixel_stride = 1;
  p.ray_merge_range_m = 0.0;
  p.ray_walk = RayWalk::kDda;
  LocalMap dda(p);
  p.ray_walk = RayWalk::kBresenham;
  LocalMap bres(p);
  const Eigen::Isometry3d T_WC = testing::StreetFlightPose(20);
  const DepthImage img = testing::RenderStreetBoxes(T_WC);
  for (LocalMap* m : {&dda, &bres}) {
    m->Recenter(T_WC.translation());
    m->InsertDepth(img, T_WC, {});
  }
  const StateDiff d = Compare(dda, bres);
  ASSERT_GT(d.free_a, 10000);
  // one frame: a hit wins over any miss in both, so the occupied voxels agree
  EXPECT_EQ(d.occ_only_a + d.occ_only_b, 0);
  // a 26-connected line skips the voxels a segment only clips at an edge or
  // a corner, which the bundle of rays mostly fills in: 2% fewer free voxels
  // (14,624 against 14,945), 1% of them not freed by the DDA
  EXPECT_LT(d.free_b, d.free_a);
  EXPECT_GT(d.free_b, d.free_a * 95 / 100) << d.free_b << " of " << d.free_a;
  EXPECT_LE(d.free_only_b, d.free_b / 50) << d.free_only_b;
}

TEST(LocalMapTest, WallInFrontOfTheCameraGivesOccupiedVoxelsAtItsDepth) {
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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

// Walker residue (issue 29). A walker seen while no detection was at hand
// (two frames: the default's two hits) leaves its voxels occupied; 1 s later
// it is tracked 1 m further on and its box is cleared there. The authors'
// removePointCloud clears only the box at the track's current position, so
// the voxels it walked through stay occupied, as they do here, until a frame
// sees through them; then they are free.
TEST(LocalMapTest, AWalkersOldVoxelsStayUntilSeenFreeAsTheAuthorsRuleLeavesThem) {
  MapParams p;  // two hits
  LocalMap map(p);
  map.Recenter({2.0, 0.0, 0.0});
  const Eigen::Vector3d walked(2.0, 0.0, 0.0);
  auto walker_at = [](double y) {
    return [y](int u, int v) {
      // the walker's columns at 2 m (|y - walker| < 0.2 m), a wall at 3.5 m elsewhere
      const double y_px = -(u + 0.5 - 80.0) / 80.0 * std::tan(0.75) * 2.0;
      return (std::abs(y_px - y) < 0.2 && std::abs(v - 60) < 40) ? 2.0 : 3.5;
    };
  };
  const DepthImage there = MakeDepth(160, 120, 1.5, walker_at(0.0));
  map.InsertDepth(there, Eigen::Isometry3d::Identity(), {});
  map.InsertDepth(there, Eigen::Isometry3d::Identity(), {});
  ASSERT_TRUE(map.IsOccupied(walked));  // no detection: inserted like any surface
  // 1 s later: detected 1 m to the left, its box cleared there, not where it was
  const DepthImage moved = MakeDepth(160, 120, 1.5, walker_at(1.0));
  const Eigen::AlignedBox3d box(Eigen::Vector3d(1.7, 0.7, -1.2), Eigen::Vector3d(2.3, 1.3, 1.2));
  ASSERT_FALSE(box.contains(walked));
  // the camera looks past the old place from the side only (rays to the wall
  // beside it), so nothing walks through the old voxel
  Eigen::Isometry3d aside = Eigen::Isometry3d::Identity();
  aside.translation() = Eigen::Vector3d(0.0, 1.5, 0.0);
  map.InsertDepth(MakeDepth(160, 120, 0.5, [](int, int) { return 3.5; }), aside, {box});
  EXPECT_TRUE(map.IsOccupied(walked)) << "the authors' rule clears only the box where the walker is now";
  // a frame that sees through the old place frees it (misses outweigh the two hits)
  for (int k = 0; k < 4; ++k) map.InsertDepth(moved, Eigen::Isometry3d::Identity(), {box});
  EXPECT_FALSE(map.IsOccupied(walked));
}

TEST(LocalMapTest, RotatedAndTranslatedCameraHitsWhereTheGeometrySays) {
  MapParams p = OneHit();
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
  MapParams p = OneHit();
  p.pixel_stride = 1;  // every pixel is a point: noise has no planar runs to skip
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

TEST(LocalMapTest, PixelStrideKeepsTheVoxelsOfAWall) {
  // a wall facing the camera: the grid pixels' voxels and the skipped ones agree
  const DepthImage img = MakeDepth(320, 240, core::DegToRad(80.0), [](int, int) { return 3.05; });
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  MapParams p = OneHit();
  p.ray_merge_range_m = 0.0;
  p.pixel_stride = 1;
  LocalMap exact(p);
  exact.Recenter({2.0, 0.0, 0.0});
  exact.InsertDepth(img, T_WC, {});
  ASSERT_GT(Occupied(exact).size(), 300u);
  for (int stride : {2, 3, 4}) {
    p.pixel_stride = stride;
    LocalMap map(p);
    map.Recenter({2.0, 0.0, 0.0});
    map.InsertDepth(img, T_WC, {});
    const StateDiff d = Compare(exact, map);
    EXPECT_EQ(d.occ_only_a + d.occ_only_b + d.free_only_a + d.free_only_b, 0) << "stride " << stride;
  }
}

TEST(LocalMapTest, PixelStrideChangesFewVoxelsOfAStreet) {
  // a flight through boxes, facades and a pole: stride 2 against every pixel
  MapParams p = OneHit();
  p.ray_merge_range_m = 0.0;
  p.pixel_stride = 1;
  LocalMap exact(p);
  p.pixel_stride = 2;
  LocalMap strided(p);
  for (int k = 0; k < 40; ++k) {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(3 * k);
    const DepthImage img = testing::RenderStreetBoxes(T_WC);
    for (LocalMap* m : {&exact, &strided}) {
      m->Recenter(T_WC.translation());
      m->InsertDepth(img, T_WC, {});
    }
  }
  const StateDiff d = Compare(exact, strided);
  ASSERT_GT(d.occ_a, 2000);
  ASSERT_GT(d.free_a, 20000);
  EXPECT_LE(d.occ_only_a + d.occ_only_b, d.occ_a / 1000) << d.occ_only_a << " " << d.occ_only_b;
  EXPECT_LE(d.free_only_a + d.free_only_b, d.free_a / 2000) << d.free_only_a << " " << d.free_only_b;
}

TEST(LocalMapTest, MergedRaysFreeNearlyTheExactFreeSpace) {
  MapParams p = OneHit();
  p.pixel_stride = 1;
  p.ray_merge_range_m = 0.0;
  LocalMap exact(p);
  p.ray_merge_range_m = 1.0;
  LocalMap merged(p);
  // one frame: the same hits, a subset of the free voxels
  {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(20);
    const DepthImage img = testing::RenderStreetBoxes(T_WC);
    for (LocalMap* m : {&exact, &merged}) {
      m->Recenter(T_WC.translation());
      m->InsertDepth(img, T_WC, {});
    }
    const StateDiff d = Compare(exact, merged);
    ASSERT_GT(d.free_a, 10000);
    EXPECT_EQ(d.occ_only_a + d.occ_only_b, 0);
    EXPECT_EQ(d.free_only_b, 0);
    EXPECT_LE(d.free_only_a, d.free_a / 200) << d.free_only_a;
  }
  // a flight: a merged ray only skips misses, so no voxel's log-odds is below
  // the exact one, and few differ in state
  for (int k = 1; k < 40; ++k) {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(20 + 3 * k);
    const DepthImage img = testing::RenderStreetBoxes(T_WC);
    for (LocalMap* m : {&exact, &merged}) {
      m->Recenter(T_WC.translation());
      m->InsertDepth(img, T_WC, {});
    }
  }
  const Eigen::Vector3i o = exact.OriginIndex();
  for (int z = 0; z < exact.Size(); ++z)
    for (int y = 0; y < exact.Size(); ++y)
      for (int x = 0; x < exact.Size(); ++x) {
        const Eigen::Vector3i i = o + Eigen::Vector3i(x, y, z);
        ASSERT_GE(merged.LogOdds(i), exact.LogOdds(i)) << i.transpose();
      }
  const StateDiff d = Compare(exact, merged);
  EXPECT_EQ(d.free_only_b, 0);
  EXPECT_EQ(d.occ_only_a, 0);
  EXPECT_LE(d.free_only_a, d.free_a / 1000) << d.free_only_a;
  EXPECT_LE(d.occ_only_b, d.occ_a / 1000) << d.occ_only_b;
}

// with either free-space rule (map.free_space), one hit or two to occupy,
// and with the plain code in place of the AVX2 kernels
TEST(LocalMapTest, TheSameFramesGiveABitIdenticalMap) {
  for (const FreeSpace rule : {FreeSpace::kRays, FreeSpace::kProjective})
    for (const bool one_hit : {true, false}) {
      MapParams p = one_hit ? OneHit() : MapParams{};
      p.free_space = rule;
      LocalMap a(p), b(p), plain(p);
      plain.SetScalarKernels(true);
      const Eigen::AlignedBox3d ped(Eigen::Vector3d(3.0, -0.3, 0.0), Eigen::Vector3d(3.6, 0.3, 1.8));
      for (int k = 0; k < asaa::testing::Trials(30, 3); ++k) {
        const Eigen::Isometry3d T_WC = testing::StreetFlightPose(4 * k);
        const DepthImage img = testing::RenderStreetBoxes(T_WC);
        for (LocalMap* m : {&a, &b, &plain}) {
          m->Recenter(T_WC.translation());
          m->InsertDepth(img, T_WC, {ped});
          m->UpdateDistanceField();
        }
      }
      for (const LocalMap* m : {&b, &plain}) {
        ASSERT_EQ(a.OriginIndex(), m->OriginIndex());
        size_t occupied = 0;
        testing::ForEachWindowVoxel(a, [&](const Eigen::Vector3i& i) {
          if (::testing::Test::HasFatalFailure()) return;  // the first difference only
          const float la = a.LogOdds(i), lb = m->LogOdds(i), ea = a.SquaredDistanceVoxels(i),
                      eb = m->SquaredDistanceVoxels(i);
          ASSERT_EQ(std::memcmp(&la, &lb, sizeof la), 0) << i.transpose();
          ASSERT_EQ(std::memcmp(&ea, &eb, sizeof ea), 0) << i.transpose();
          occupied += ea == 0.f;
        });
        EXPECT_GT(occupied, 500u);
      }
    }
}

TEST(LocalMapTest, CameraOutsideTheMapStillMapsWhatItSees) {
  MapParams p = OneHit();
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

TEST(LocalMapTest, PrunedExclusionBoxesDropExactlyThePointsInAnyBox) {
  // random poses and fields of view, random depths filling the frustum, and
  // random boxes in front of, beside, behind, around and beyond the camera:
  // the occupied voxels are exactly the end voxels of the hit points in no
  // box (each point tested against every box here), less the voxels whose
  // centre is in a box
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  MapParams p = OneHit();
  p.pixel_stride = 1;        // every pixel is a point
  p.ray_merge_range_m = 0.0;  // every ray to the camera
  int dropped = 0, kept = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const double hfov = trial % 2 == 0 ? 1.5 : 2.6;
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.linear() = Eigen::AngleAxisd(uniform(-M_PI, M_PI), Eigen::Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3), 1.0)
                                                                 .normalized())
                        .toRotationMatrix();
    T_WC.translation() = Eigen::Vector3d(uniform(-0.5, 0.5), uniform(-0.5, 0.5), uniform(-0.5, 0.5));
    std::vector<Eigen::AlignedBox3d> boxes;
    for (int k = 0; k < 24; ++k) {
      // centres up to 7 m away in any direction (a few around the camera), sizes 0.1-3 m
      const Eigen::Vector3d c = k < 3 ? T_WC.translation() + Eigen::Vector3d(uniform(-0.3, 0.3), uniform(-0.3, 0.3),
                                                                               uniform(-0.3, 0.3))
                                      : T_WC.translation() + Eigen::Vector3d(uniform(-7.0, 7.0), uniform(-7.0, 7.0),
                                                                               uniform(-3.0, 3.0));
      const Eigen::Vector3d half(uniform(0.05, 1.5), uniform(0.05, 1.5), uniform(0.05, 1.5));
      boxes.emplace_back(c - half, c + half);
    }
    boxes.emplace_back();  // an empty box
    // depths: mostly inside a box the pixel's ray crosses (so points lie in
    // boxes up to their edges), else anywhere, a few missing
    const CameraIntrinsics K = CameraIntrinsics::FromFov(160, 120, hfov);
    std::vector<double> depths(160 * 120);
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        double& d = depths[v * 160 + u];
        d = unit(rng) < 0.05 ? 0.0 : uniform(0.1, 7.0);
        if (unit(rng) < 0.3) continue;
        // the depth interval of the ray inside each box (slabs), one box at random
        const Eigen::Vector3d dir_W = T_WC.linear() * K.BackProject(u + 0.5, v + 0.5, 1.0);
        std::vector<std::pair<double, double>> spans;
        for (const auto& b : boxes) {
          if (b.isEmpty()) continue;
          double t0 = 0.1, t1 = 7.0;
          for (int ax = 0; ax < 3; ++ax) {
            const double o = T_WC.translation()[ax], dd = dir_W[ax];
            double ta = (b.min()[ax] - o) / dd, tb = (b.max()[ax] - o) / dd;
            if (ta > tb) std::swap(ta, tb);
            t0 = std::max(t0, ta);
            t1 = std::min(t1, tb);
          }
          if (t0 < t1) spans.emplace_back(t0, t1);
        }
        if (spans.empty()) continue;
        const auto& sp = spans[static_cast<size_t>(unit(rng) * spans.size()) % spans.size()];
        d = uniform(sp.first, sp.second);
      }
    const DepthImage img = MakeDepth(160, 120, hfov, [&](int u, int v) { return depths[v * 160 + u]; });
    LocalMap map(p);
    map.Recenter(T_WC.translation());
    map.InsertDepth(img, T_WC, boxes);
    auto in_any = [&](const Eigen::Vector3d& x) {
      return std::any_of(boxes.begin(), boxes.end(), [&](const Eigen::AlignedBox3d& b) { return b.contains(x); });
    };
    std::set<std::tuple<int, int, int>> expected;
    for (int v = 0; v < 120; ++v)
      for (int u = 0; u < 160; ++u) {
        if (!(img.At(u, v) > 0.f)) continue;
        const Eigen::Vector3d p_C = img.K.BackProject(u + 0.5, v + 0.5, img.At(u, v));
        const double r = p_C.norm();
        if (r < p.min_range_m || r > p.max_range_m) continue;
        const Eigen::Vector3d p_W = T_WC * p_C;
        if (in_any(p_W)) {
          ++dropped;
          continue;
        }
        ++kept;
        const Eigen::Vector3i i = map.IndexOf(p_W);
        if (map.ContainsIndex(i) && !in_any(map.CentreOf(i))) expected.insert({i.x(), i.y(), i.z()});
      }
    std::set<std::tuple<int, int, int>> occ;
    for (const auto& i : Occupied(map)) occ.insert({i.x(), i.y(), i.z()});
    EXPECT_EQ(occ, expected) << "trial " << trial;
  }
  // the boxes hold a good share of the points
  EXPECT_GT(dropped, 10000);
  EXPECT_GT(kept, 10000);
}

TEST(LocalMapTest, ExclusionBoxesAreCentredOnThePredictedObstacles) {
  MapParams p = OneHit();
  ObstaclePrediction o;
  o.stamp_s = 1.0;
  o.p_W = Eigen::Vector3d(1.0, 2.0, 0.9);
  o.v_W = Eigen::Vector3d(1.0, 0.0, 0.0);
  o.last_seen_s = 1.4;  // detected in the newest detection frame
  const auto boxes = ExclusionBoxes({o}, 1.5, p);
  ASSERT_EQ(boxes.size(), 1u);
  EXPECT_TRUE(boxes[0].min().isApprox(Eigen::Vector3d(1.2, 1.7, -0.3)));
  EXPECT_TRUE(boxes[0].max().isApprox(Eigen::Vector3d(1.8, 2.3, 2.1)));
}

TEST(LocalMapTest, ExclusionBoxesOnlyAroundTheNewestDetections) {
  MapParams p = OneHit();
  ObstaclePrediction o;
  o.stamp_s = 1.0;
  o.last_seen_s = 1.0;
  EXPECT_EQ(ExclusionBoxes({o}, 1.0 + p.clear_box_max_age_s, p).size(), 1u);
  EXPECT_TRUE(ExclusionBoxes({o}, 1.0 + p.clear_box_max_age_s + 1e-6, p).empty());
}

TEST(LocalMapTest, APoleNextToAPersonDetectedOneSecondEarlierStaysInTheMap) {
  // a pole at 2 m, a person was detected beside it 1 s before this frame and
  // is not in it; a person detected in the newest detection frame would box it out
  MapParams p = OneHit();
  const Eigen::AlignedBox3d pole(Eigen::Vector3d(1.95, -0.05, 0.0), Eigen::Vector3d(2.05, 0.05, 2.5));
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.0, 0.0, 1.2);
  const DepthImage img = testing::RenderAxisBoxes({pole}, T_WC, 160, 120, core::DegToRad(80.0), 30.0);
  ObstaclePrediction person;
  person.stamp_s = 9.0;
  person.last_seen_s = 9.0;
  person.p_W = Eigen::Vector3d(2.0, 0.25, 0.875);  // beside the pole, standing still
  const double t_frame = 10.0;
  for (const bool recent : {false, true}) {
    person.last_seen_s = recent ? t_frame - 0.15 : t_frame - 1.0;
    LocalMap map(p);
    map.Recenter(T_WC.translation());
    for (int k = 0; k < 3; ++k) map.InsertDepth(img, T_WC, ExclusionBoxes({person}, t_frame, p));
    EXPECT_EQ(map.IsOccupied({2.0, 0.0, 1.2}), !recent) << recent;
  }
}

TEST(LocalMapTest, ObservedFreeNeedsTwoMissesAndNeverHoldsForUnseenSpace) {
  MapParams p = OneHit();
  LocalMap map(p);
  map.Recenter({1.0, 0.0, 0.0});
  const DepthImage img = MakeDepth(64, 48, 1.2, [](int, int) { return 2.0; });
  const Eigen::Vector3d before(1.0, 0.0, 0.0), wall(2.0, 0.0, 0.0), behind(2.5, 0.0, 0.0);
  EXPECT_FALSE(map.ObservedFree(before));  // empty map: nothing seen
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_FALSE(map.ObservedFree(before));  // one miss is at the threshold, not below it
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_TRUE(map.ObservedFree(before));
  EXPECT_FALSE(map.ObservedFree(wall));
  EXPECT_FALSE(map.ObservedFree(behind));
  EXPECT_FALSE(map.ObservedFree({100.0, 0.0, 0.0}));  // outside the map
  // a cleared exclusion box is observed free at once (the authors' removal)
  const Eigen::AlignedBox3d box(Eigen::Vector3d(2.2, -0.3, -0.3), Eigen::Vector3d(2.8, 0.3, 0.3));
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {box});
  EXPECT_TRUE(map.ObservedFree(behind));
  // the threshold is the key's: at 0 a single miss suffices
  MapParams q = p;
  q.free_threshold = 0.0;
  LocalMap one(q);
  one.Recenter({1.0, 0.0, 0.0});
  one.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  EXPECT_TRUE(one.ObservedFree(before));
}

TEST(LocalMapTest, OccupancyBitsRememberWhatWasOccupied) {
  MapParams p = OneHit();
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});
  map.SetOccupied({1.0, 0.5, 0.2}, true);
  OccupancyBits bits;
  map.CopyOccupancy(&bits);
  map.SetOccupied({1.0, 0.5, 0.2}, false);
  EXPECT_TRUE(bits.NearOccupied({1.0, 0.5, 0.2}, 0));
  EXPECT_TRUE(bits.NearOccupied({1.0 + p.resolution_m, 0.5, 0.2}, 1));
  EXPECT_FALSE(bits.NearOccupied({1.0 + 2 * p.resolution_m, 0.5, 0.2}, 1));
  EXPECT_FALSE(bits.NearOccupied({100.0, 0.5, 0.2}, 1));
}

TEST(LocalMapTest, CopiedOccupancyBitsAgreeWithEveryVoxel) {
  // the word-at-a-time copy against the map's own per-voxel answer, on maps
  // of one word (4^3) and of 4096 words (64^3), a third of the voxels set
  for (const int log2 : {2, 6}) {
    MapParams p = OneHit();
    p.size_log2 = log2;
    LocalMap map(p);
    map.Recenter({0.3, -0.2, 1.0});
    const int n = 1 << log2;
    const Eigen::Vector3i o = map.OriginIndex();
    auto centre = [&](int x, int y, int z) {
      return Eigen::Vector3d((o.x() + x + 0.5) * p.resolution_m, (o.y() + y + 0.5) * p.resolution_m,
                             (o.z() + z + 0.5) * p.resolution_m);
    };
    std::mt19937 rng(log2);
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x)
          if (rng() % 3 == 0) map.SetOccupied(centre(x, y, z), true);
    OccupancyBits bits;
    map.CopyOccupancy(&bits);
    ASSERT_EQ(bits.bits.size(), static_cast<size_t>(n * n * n / 64));
    int occupied = 0;
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3d c = centre(x, y, z);
          ASSERT_EQ(bits.NearOccupied(c, 0), map.IsOccupied(c)) << x << " " << y << " " << z;
          occupied += map.IsOccupied(c) ? 1 : 0;
        }
    EXPECT_GT(occupied, n * n * n / 4);
    EXPECT_LT(occupied, n * n * n / 2);
  }
}

TEST(LocalMapTest, OutsideTheMapDistanceReturnsFalse) {
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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
  MapParams p = OneHit();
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
  p = MapParams();
  p.pixel_stride = 0;
  try {
    LocalMap map(p);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), HasSubstr("map.pixel_stride"));
  }
  p = MapParams();
  p.ray_merge_range_m = -1.0;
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
