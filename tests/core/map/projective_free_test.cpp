// Projective free space of LocalMap (map.free_space "projective",
// core/map/projective_free.hpp): the voxels freed against a brute-force
// reference on synthetic frames, the hit rule unchanged, pixels without a
// ray, the frustum and the range limit, determinism.

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <stdexcept>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/map/local_map.hpp"
#include "core/units.hpp"
#include "tests/core/map/box_scene.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::core {
namespace {

using testing::MakeDepth;

// one hit marks a voxel occupied, so one frame's hits are visible
MapParams OneHitProjective() {
  MapParams p;
  p.occupied_threshold = 0.0;
  p.free_space = FreeSpace::kProjective;
  return p;
}



// the rule written out voxel by voxel: the pixel of the voxel centre's
// projection, the least free depth over its pixel_stride block (0 without a
// ray, the depth at max range beyond it, the hit's depth less half a voxel
// diagonal), the range sphere
struct Reference {
  const MapParams& p;
  const DepthImage& img;
  Eigen::Isometry3d T_WC;
  std::vector<Eigen::AlignedBox3d> exclusion_W;

  // how far pixel (u, v)'s ray frees space (m, optical depth)
  [[nodiscard]] double PixelFree(int u, int v) const {
    const double dep = img.At(u, v);
    if (!(dep > 0.0) || !std::isfinite(dep)) return 0.0;
    const Eigen::Vector3d p_C = img.K.BackProject(u + 0.5, v + 0.5, dep);
    const double r = p_C.norm();
    if (r < p.min_range_m) return 0.0;
    if (r > p.max_range_m) return dep * p.max_range_m / r;
    for (const auto& box : exclusion_W)
      if (box.contains(T_WC * p_C)) return 0.0;
    return std::max(0.0, dep - 0.5 * std::sqrt(3.0) * p.resolution_m);
  }
  // true when the voxel of centre c_W is freed
  [[nodiscard]] bool Frees(const Eigen::Vector3d& c_W) const {
    const Eigen::Vector3d p_C = T_WC.inverse() * c_W;
    if (!(p_C.x() > 1e-3) || p_C.norm() > p.max_range_m) return false;
    const double U = img.K.cx - img.K.fx * p_C.y() / p_C.x(), V = img.K.cy - img.K.fy * p_C.z() / p_C.x();
    if (!(U >= 0.0 && U < img.K.width && V >= 0.0 && V < img.K.height)) return false;
    const int s = p.pixel_stride;
    const int u0 = static_cast<int>(U) / s * s, v0 = static_cast<int>(V) / s * s;
    double bound = std::numeric_limits<double>::infinity();
    for (int v = v0; v < std::min(v0 + s, img.K.height); ++v)
      for (int u = u0; u < std::min(u0 + s, img.K.width); ++u) bound = std::min(bound, PixelFree(u, v));
    return p_C.x() < static_cast<double>(static_cast<float>(bound));
  }
};

// voxels of the map whose state after one frame disagrees with the reference:
// freed (log-odds log_odds_miss) exactly where it says, unless a hit (log_odds_hit)
int Disagreements(const LocalMap& map, const Reference& ref, int* freed) {
  int bad = 0;
  *freed = 0;
  const float miss = static_cast<float>(ref.p.log_odds_miss), hit = static_cast<float>(ref.p.log_odds_hit);
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    const float l = map.LogOdds(i);
    if (l == hit) return;
    const bool want = ref.Frees(map.CentreOf(i));
    *freed += l == miss;
    bad += want ? l != miss : l != 0.f;
  });
  return bad;
}

TEST(ProjectiveFreeTest, AWallFreesExactlyTheVoxelsBeforeItInsideTheFrustumAndRange) {
  const MapParams p = OneHitProjective();
  LocalMap map(p);
  map.Recenter({2.0, 0.0, 0.0});
  const double wall_x = 3.05;
  const DepthImage img = MakeDepth(320, 240, 1.5, [&](int, int) { return wall_x; });
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  map.InsertDepth(img, T_WC, {});
  int freed = 0;
  EXPECT_EQ(Disagreements(map, Reference{p, img, T_WC, {}}, &freed), 0);
  EXPECT_GT(freed, 10000);
  EXPECT_GT(map.LastProjectedVoxels(), static_cast<size_t>(freed));
  // along the optical axis: free to the wall less the margin, hit at the
  // wall, unknown behind it
  for (double x = 0.05; x < wall_x - 0.11; x += 0.02)
    EXPECT_FLOAT_EQ(map.LogOdds(map.IndexOf({x, 0.02, 0.03})), static_cast<float>(p.log_odds_miss)) << x;
  EXPECT_FLOAT_EQ(map.LogOdds(map.IndexOf({wall_x, 0.02, 0.03})), static_cast<float>(p.log_odds_hit));
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    if (map.CentreOf(i).x() > wall_x + p.resolution_m) {
      ASSERT_EQ(map.LogOdds(i), 0.f) << i.transpose();
    }
  });
}

TEST(ProjectiveFreeTest, TheHitsAreTheRaysHits) {
  MapParams rays_p = OneHitProjective();
  rays_p.free_space = FreeSpace::kRays;
  LocalMap rays(rays_p), proj(OneHitProjective());
  for (int k = 0; k < asaa::testing::Trials(6, 2); ++k) {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(7 * k);
    const DepthImage img = testing::RenderStreetBoxes(T_WC);
    for (LocalMap* m : {&rays, &proj}) {
      m->Clear();
      m->Recenter(T_WC.translation());
      m->InsertDepth(img, T_WC, {});
    }
    EXPECT_EQ(rays.LastInsertedEnds(), proj.LastInsertedEnds());
    int n_occ = 0;
    testing::ForEachWindowVoxel(rays, [&](const Eigen::Vector3i& i) {
      const bool a = rays.LogOdds(i) > 0.f, b = proj.LogOdds(i) > 0.f;
      n_occ += a;
      ASSERT_EQ(a, b) << k << ": " << i.transpose();
    });
    EXPECT_GT(n_occ, 300) << k;
  }
}

TEST(ProjectiveFreeTest, StreetFramesFreeWhatTheReferenceFrees) {
  const MapParams p = OneHitProjective();
  LocalMap map(p);
  const Eigen::AlignedBox3d ped(Eigen::Vector3d(3.0, -0.3, 0.0), Eigen::Vector3d(3.6, 0.3, 1.8));
  for (int k = 0; k < asaa::testing::Trials(6, 2); ++k) {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(9 * k);
    const DepthImage img = testing::RenderStreetBoxes(T_WC);
    map.Clear();
    map.Recenter(T_WC.translation());
    map.InsertDepth(img, T_WC, {ped});
    // the pedestrian's box is cleared to log_odds_min after the frame
    const Reference ref{p, img, T_WC, {ped}};
    int bad = 0, freed = 0;
    const float miss = static_cast<float>(p.log_odds_miss), hit = static_cast<float>(p.log_odds_hit);
    testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
      const float l = map.LogOdds(i);
      if (l == hit || ped.contains(map.CentreOf(i))) return;
      freed += l == miss;
      bad += ref.Frees(map.CentreOf(i)) ? l != miss : l != 0.f;
    });
    EXPECT_EQ(bad, 0) << k;
    EXPECT_GT(freed, 5000) << k;
  }
}

// seeded random cameras (any orientation, inside or outside the window),
// image sizes, strides, resolutions and ranges, over random boxes with
// dropouts: the voxels freed are the reference's
TEST(ProjectiveFreeTest, RandomCamerasAndParametersFreeWhatTheReferenceFrees) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int trials = asaa::testing::Trials(40, 6);
  int nontrivial = 0;  // trials that freed more than 100 voxels
  for (int k = 0; k < trials; ++k) {
    MapParams p = OneHitProjective();
    p.size_log2 = 4 + static_cast<int>(unit(rng) * 3);  // 16-64 voxels a side
    p.resolution_m = 0.05 + 0.2 * unit(rng);
    p.max_range_m = 1.0 + 6.0 * unit(rng);
    p.min_range_m = 0.3 * unit(rng);
    p.pixel_stride = 1 + static_cast<int>(unit(rng) * 5);
    const int w = 16 + static_cast<int>(unit(rng) * 100), h = 12 + static_cast<int>(unit(rng) * 80);
    const double hfov = 0.5 + 2.0 * unit(rng);
    Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
    T_WC.linear() = Eigen::Quaterniond(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5)
                        .normalized()
                        .toRotationMatrix();
    T_WC.translation() = Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 4.0;
    // a room of six walls 1.5-8 m from the camera (some beyond range) and boxes in it
    std::vector<Eigen::AlignedBox3d> boxes;
    for (int a = 0; a < 3; ++a)
      for (int side = -1; side <= 1; side += 2) {
        Eigen::Vector3d lo = T_WC.translation() - Eigen::Vector3d::Constant(20.0);
        Eigen::Vector3d hi = T_WC.translation() + Eigen::Vector3d::Constant(20.0);
        const double d = T_WC.translation()[a] + side * (1.5 + 6.5 * unit(rng));
        lo[a] = side < 0 ? d - 0.3 : d;
        hi[a] = side < 0 ? d : d + 0.3;
        boxes.emplace_back(lo, hi);
      }
    for (int b = 0; b < 6; ++b) {
      const Eigen::Vector3d c = Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 12.0;
      const Eigen::Vector3d half = Eigen::Vector3d(unit(rng), unit(rng), unit(rng)) * 2.0 + Eigen::Vector3d::Constant(0.1);
      boxes.emplace_back(c - half, c + half);
    }
    DepthImage img = testing::RenderAxisBoxes(boxes, T_WC, w, h, hfov, 2.0 * p.max_range_m);
    for (float& d : img.depth_m)
      if (unit(rng) < 0.05) d = unit(rng) < 0.5 ? 0.f : std::numeric_limits<float>::quiet_NaN();
    const Eigen::AlignedBox3d ped(T_WC * Eigen::Vector3d(2.0, -0.3, -0.5), T_WC * Eigen::Vector3d(2.6, 0.3, 0.5));
    const Eigen::AlignedBox3d ped_box(ped.min().cwiseMin(ped.max()), ped.max().cwiseMax(ped.min()));
    LocalMap map(p);
    map.Recenter(T_WC.translation() + Eigen::Vector3d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5) * 3.0);
    map.InsertDepth(img, T_WC, {ped_box});
    const Reference ref{p, img, T_WC, {ped_box}};
    const float miss = static_cast<float>(p.log_odds_miss), hit = static_cast<float>(p.log_odds_hit);
    int bad = 0, freed = 0;
    testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
      const float l = map.LogOdds(i);
      if (l == hit || ped_box.contains(map.CentreOf(i))) return;
      freed += l == miss;
      bad += ref.Frees(map.CentreOf(i)) ? l != miss : l != 0.f;
    });
    EXPECT_EQ(bad, 0) << k;
    nontrivial += freed > 100;
  }
  // a camera inside a box, or a small window out of view, frees nothing
  EXPECT_GE(nontrivial, trials / 2);
}

TEST(ProjectiveFreeTest, PixelsWithoutDepthFreeNothingAlongThem) {
  const MapParams p = OneHitProjective();
  // no depth, NaN, or too close everywhere: nothing changes
  {
    LocalMap map(p);
    map.Recenter({0.0, 0.0, 0.0});
    const DepthImage img = MakeDepth(32, 24, 1.2, [](int u, int) {
      return u < 10 ? std::nan("") : (u < 20 ? 0.0 : 0.1);
    });
    map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
    testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) { ASSERT_EQ(map.LogOdds(i), 0.f); });
  }
  // a wall with a hole of no depth (columns 150-169, rows 100-139): no voxel
  // whose centre projects into the hole is freed (the wall voxels at its rim
  // are hit by the pixels around it)
  LocalMap map(p);
  map.Recenter({2.0, 0.0, 0.0});
  const auto in_hole = [](double u, double v) { return u >= 150 && u < 170 && v >= 100 && v < 140; };
  const DepthImage img =
      MakeDepth(320, 240, 1.5, [&](int u, int v) { return in_hole(u + 0.5, v + 0.5) ? 0.0 : 3.05; });
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  T_WC.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  map.InsertDepth(img, T_WC, {});
  int in_hole_voxels = 0, freed = 0;
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    Eigen::Vector2d uv;
    if (!img.K.Project(T_WC.inverse() * map.CentreOf(i), &uv) || !in_hole(uv.x(), uv.y())) return;
    ++in_hole_voxels;
    ASSERT_GE(map.LogOdds(i), 0.f) << i.transpose();
  });
  EXPECT_GT(in_hole_voxels, 100);
  EXPECT_EQ(Disagreements(map, Reference{p, img, T_WC, {}}, &freed), 0);
  EXPECT_GT(freed, 10000);
}

TEST(ProjectiveFreeTest, VoxelsOutsideTheFrustumAreNeverTouched) {
  const MapParams p = OneHitProjective();
  LocalMap map(p);
  for (int k = 0; k < asaa::testing::Trials(6, 2); ++k) {
    const Eigen::Isometry3d T_WC = testing::StreetFlightPose(11 * k + 3);
    map.Clear();
    map.Recenter(T_WC.translation());
    // depth everywhere beyond max range: everything in view within range is freed
    const DepthImage img = MakeDepth(160, 120, DegToRad(80.0), [](int, int) { return 20.0; });
    map.InsertDepth(img, T_WC, {});
    int inside = 0, outside = 0;
    testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
      if (map.LogOdds(i) == 0.f) return;
      const Eigen::Vector3d p_C = T_WC.inverse() * map.CentreOf(i);
      Eigen::Vector2d uv;
      const bool in_view = img.K.Project(p_C, &uv) && uv.x() >= 0.0 && uv.x() < 160.0 && uv.y() >= 0.0 &&
                           uv.y() < 120.0 && p_C.norm() <= p.max_range_m;
      (in_view ? inside : outside)++;
    });
    EXPECT_EQ(outside, 0) << k;
    EXPECT_GT(inside, 10000) << k;
  }
}

TEST(ProjectiveFreeTest, BeyondMaxRangeFreeSpaceStopsAtMaxRange) {
  const MapParams p = OneHitProjective();
  LocalMap map(p);
  map.Recenter({3.0, 0.0, 0.0});  // covers x in [-0.84, 6.84)
  const DepthImage img = MakeDepth(64, 48, 1.2, [](int, int) { return 7.0; });
  map.InsertDepth(img, Eigen::Isometry3d::Identity(), {});
  double farthest = 0.0;
  int occupied = 0;
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    const float l = map.LogOdds(i);
    occupied += l > 0.f;
    if (l < 0.f) farthest = std::max(farthest, map.CentreOf(i).norm());
  });
  EXPECT_EQ(occupied, 0);
  EXPECT_LE(farthest, p.max_range_m);
  EXPECT_GT(farthest, p.max_range_m - p.resolution_m);
  EXPECT_LT(map.LogOdds(map.IndexOf({4.9, 0.0, 0.0})), 0.f);
  EXPECT_LT(map.LogOdds(map.IndexOf({2.0, 0.0, 0.0})), 0.f);
  EXPECT_EQ(map.LogOdds(map.IndexOf({5.3, 0.0, 0.0})), 0.f);
  int freed = 0;
  EXPECT_EQ(Disagreements(map, Reference{p, img, Eigen::Isometry3d::Identity(), {}}, &freed), 0);
}

}  // namespace
}  // namespace asaa::core
