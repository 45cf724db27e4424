// The truncated EDF of LocalMap against brute-force nearest-occupied search.

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/local_map.hpp"

namespace asaa::core {
namespace {

std::vector<Eigen::Vector3i> OccupiedIndices(const LocalMap& map) {
  std::vector<Eigen::Vector3i> occ;
  const Eigen::Vector3i o = map.OriginIndex();
  const int n = map.Size();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Eigen::Vector3i i = o + Eigen::Vector3i(x, y, z);
        if (map.LogOdds(i) > map.Params().occupied_threshold) occ.push_back(i);
      }
  return occ;
}

// compare every voxel's field with the brute-force nearest occupied centre
void ExpectMatchesBruteForce(const LocalMap& map, int* checked_below) {
  const std::vector<Eigen::Vector3i> occ = OccupiedIndices(map);
  const MapParams& p = map.Params();
  const double t_vox = p.truncation_m / p.resolution_m;
  const Eigen::Vector3i o = map.OriginIndex();
  const int n = map.Size();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Eigen::Vector3i i = o + Eigen::Vector3i(x, y, z);
        int best = std::numeric_limits<int>::max();
        for (const auto& q : occ) best = std::min(best, (q - i).squaredNorm());
        double d = -1.0;
        ASSERT_TRUE(map.Distance(map.CentreOf(i), &d));
        if (best < t_vox * t_vox) {
          ASSERT_EQ(map.SquaredDistanceVoxels(i), static_cast<float>(best)) << i.transpose();
          ASSERT_NEAR(d, std::sqrt(static_cast<double>(best)) * p.resolution_m, 1e-6) << i.transpose();
          ++*checked_below;
        } else {
          ASSERT_TRUE(std::isinf(map.SquaredDistanceVoxels(i))) << i.transpose();
          ASSERT_DOUBLE_EQ(d, p.truncation_m) << i.transpose();
        }
      }
}

MapParams SmallParams(std::mt19937_64* rng) {
  MapParams p;
  p.size_log2 = 4;
  p.resolution_m = 0.1;
  const double truncs[] = {0.25, 0.45, 0.95, 2.05};
  p.truncation_m = truncs[std::uniform_int_distribution<int>(0, 3)(*rng)];
  return p;
}

void FillRandom(LocalMap* map, double density, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const Eigen::Vector3i o = map->OriginIndex();
  const int n = map->Size();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x)
        if (u(*rng) < density) map->SetOccupied(map->CentreOf(o + Eigen::Vector3i(x, y, z)), true);
}

TEST(DistanceFieldTest, EqualsBruteForceOnRandomGrids) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  const double densities[] = {0.001, 0.005, 0.02, 0.08, 0.3};
  int checked_below = 0;
  for (int trial = 0; trial < 200; ++trial) {
    LocalMap map(SmallParams(&rng));
    map.Recenter({pos(rng), pos(rng), pos(rng)});
    FillRandom(&map, densities[trial % 5], &rng);
    map.UpdateDistanceField();
    ExpectMatchesBruteForce(map, &checked_below);
  }
  EXPECT_GT(checked_below, 100000);
}

TEST(DistanceFieldTest, EqualsBruteForceAfterRecentringAcrossTheWrap) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> pos(-3.0, 3.0);
  std::uniform_int_distribution<int> shift(-6, 6);
  const double densities[] = {0.003, 0.01, 0.04};
  int checked_below = 0;
  for (int trial = 0; trial < 60; ++trial) {
    LocalMap map(SmallParams(&rng));
    Eigen::Vector3d c(pos(rng), pos(rng), pos(rng));
    map.Recenter(c);
    FillRandom(&map, densities[trial % 3], &rng);
    map.UpdateDistanceField();
    for (int step = 0; step < 4; ++step) {
      // shift by whole voxels (sometimes far), add a few obstacles, update incrementally
      const int far = (step == 3 && trial % 4 == 0) ? 20 : 1;
      c += map.Resolution() * far * Eigen::Vector3d(shift(rng), shift(rng), shift(rng));
      map.Recenter(c);
      std::uniform_int_distribution<int> cell(0, map.Size() - 1);
      for (int k = 0; k < 3; ++k)
        map.SetOccupied(map.CentreOf(map.OriginIndex() + Eigen::Vector3i(cell(rng), cell(rng), cell(rng))),
                        true);
      map.UpdateDistanceField();
      ExpectMatchesBruteForce(map, &checked_below);
    }
  }
  EXPECT_GT(checked_below, 10000);
}

TEST(DistanceFieldTest, IncrementalUpdateEqualsFullRecompute) {
  std::mt19937_64 rng(13);
  for (int trial = 0; trial < 50; ++trial) {
    MapParams p;
    p.size_log2 = 5;
    LocalMap map(p);
    map.Recenter({-1.3 * trial, 0.7 * trial, 0.2});
    FillRandom(&map, 0.01, &rng);
    map.UpdateDistanceField();
    // a small change: add and remove a few voxels
    std::uniform_int_distribution<int> cell(0, map.Size() - 1);
    for (int k = 0; k < 4; ++k) {
      const Eigen::Vector3i i = map.OriginIndex() + Eigen::Vector3i(cell(rng), cell(rng), cell(rng));
      map.SetOccupied(map.CentreOf(i), k % 2 == 0);
    }
    const auto occ = OccupiedIndices(map);
    if (!occ.empty()) map.SetOccupied(map.CentreOf(occ[occ.size() / 2]), false);
    LocalMap full = map;
    map.UpdateDistanceField();
    full.RecomputeDistanceField();
    const int n = map.Size();
    for (int z = 0; z < n; ++z)
      for (int y = 0; y < n; ++y)
        for (int x = 0; x < n; ++x) {
          const Eigen::Vector3i i = map.OriginIndex() + Eigen::Vector3i(x, y, z);
          const float a = map.SquaredDistanceVoxels(i), b = full.SquaredDistanceVoxels(i);
          ASSERT_TRUE(a == b || (std::isinf(a) && std::isinf(b))) << i.transpose();
        }
  }
}

TEST(DistanceFieldTest, GradientPointsAwayFromASingleObstacle) {
  MapParams p;
  p.size_log2 = 5;
  p.resolution_m = 0.1;
  p.truncation_m = 1.0;
  LocalMap map(p);
  map.Recenter({0.0, 0.0, 0.0});
  map.SetOccupied({0.05, 0.05, 0.05}, true);
  map.UpdateDistanceField();
  double d = 0.0;
  Eigen::Vector3d g;
  ASSERT_TRUE(map.DistanceGradient({0.45, 0.05, 0.05}, &d, &g));
  EXPECT_NEAR(d, 0.4, 1e-9);
  EXPECT_NEAR(g.x(), 1.0, 1e-9);
  EXPECT_NEAR(g.y(), 0.0, 1e-9);
  EXPECT_NEAR(g.z(), 0.0, 1e-9);
  EXPECT_FALSE(map.DistanceGradient({10.0, 0.0, 0.0}, &d, &g));
}

}  // namespace
}  // namespace asaa::core
