// The truncated EDF (DistanceField, and as LocalMap keeps it) against
// brute-force nearest-occupied search and full recomputation.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/units.hpp"
#include "core/map/distance_field.hpp"
#include "core/map/local_map.hpp"
#include "tests/core/map/box_scene.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::core {
namespace {

std::vector<Eigen::Vector3i> OccupiedIndices(const LocalMap& map) {
  std::vector<Eigen::Vector3i> occ;
  testing::ForEachWindowVoxel(map, [&](const Eigen::Vector3i& i) {
    if (map.LogOdds(i) > static_cast<float>(map.Params().occupied_threshold)) occ.push_back(i);
  });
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

// a 160 x 120 depth image (80 deg) of axis-aligned boxes seen from T_WC: a
// floor, a facade and boxes
DepthImage RenderBoxes(const Eigen::Isometry3d& T_WC) {
  static const std::vector<Eigen::AlignedBox3d> boxes = {
      {Eigen::Vector3d(-20.0, -20.0, -0.3), Eigen::Vector3d(40.0, 20.0, 0.0)},
      {Eigen::Vector3d(-20.0, 2.5, 0.0), Eigen::Vector3d(40.0, 3.0, 5.0)},
      {Eigen::Vector3d(2.0, -1.0, 0.0), Eigen::Vector3d(2.6, -0.4, 1.2)},
      {Eigen::Vector3d(3.5, 0.5, 0.0), Eigen::Vector3d(4.0, 1.2, 2.0)},
      {Eigen::Vector3d(6.0, -1.5, 0.0), Eigen::Vector3d(6.5, 0.0, 1.5)},
  };
  return testing::RenderAxisBoxes(boxes, T_WC, 160, 120, core::DegToRad(80.0));
}

// every voxel's field of a equals b's
void ExpectSameField(const LocalMap& a, const LocalMap& b) {
  ASSERT_EQ(a.OriginIndex(), b.OriginIndex());
  const int n = a.Size();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        const Eigen::Vector3i i = a.OriginIndex() + Eigen::Vector3i(x, y, z);
        const float ea = a.SquaredDistanceVoxels(i), eb = b.SquaredDistanceVoxels(i);
        ASSERT_TRUE(ea == eb || (std::isinf(ea) && std::isinf(eb))) << i.transpose() << ": " << ea << " " << eb;
      }
}

// a bare occupancy grid (log-odds 1 occupied, 0 not) over a window, with its field
struct Grid {
  VoxelWindow w;
  std::vector<float> log_odds;
  DistanceField field;
  Grid(int log2, double truncation_vox) : w(log2), log_odds(w.Cells(), 0.f), field(log2, truncation_vox) {}
  [[nodiscard]] OccupancyView View() const { return {log_odds.data(), 0.f}; }
  // set voxel index i (inside) and note the change
  void Set(const Eigen::Vector3i& i, bool occupied) {
    float& l = log_odds[w.Storage(i)];
    if ((l > 0.f) != occupied) field.NoteChange(i, occupied);
    l = occupied ? 1.f : 0.f;
  }
  // move the origin by shift (|shift| < N per axis): leaving voxels cleared, as LocalMap does
  void Shift(const Eigen::Vector3i& shift) {
    const Eigen::Vector3i old = w.origin;
    for (int z = old.z(); z < old.z() + w.n; ++z)
      for (int y = old.y(); y < old.y() + w.n; ++y)
        for (int x = old.x(); x < old.x() + w.n; ++x) {
          const Eigen::Vector3i i(x, y, z), r = i - old - shift;
          if ((r.array() >= 0).all() && (r.array() < w.n).all()) continue;  // stays
          if (log_odds[w.Storage(i)] > 0.f) field.NoteChange(i, false);
          log_odds[w.Storage(i)] = 0.f;
          field.ClearSlot(w.Storage(i));
        }
    w.origin += shift;
    field.NoteEntering(w, shift, View());
  }
};

// every voxel of g's field equals the brute-force squared distance to its nearest occupied voxel
void ExpectGridMatchesBruteForce(const Grid& g, double truncation_vox, int* checked_below) {
  std::vector<Eigen::Vector3i> occ;
  for (int z = 0; z < g.w.n; ++z)
    for (int y = 0; y < g.w.n; ++y)
      for (int x = 0; x < g.w.n; ++x) {
        const Eigen::Vector3i i = g.w.origin + Eigen::Vector3i(x, y, z);
        if (g.log_odds[g.w.Storage(i)] > 0.f) occ.push_back(i);
      }
  for (int z = 0; z < g.w.n; ++z)
    for (int y = 0; y < g.w.n; ++y)
      for (int x = 0; x < g.w.n; ++x) {
        const Eigen::Vector3i i = g.w.origin + Eigen::Vector3i(x, y, z);
        int best = std::numeric_limits<int>::max();
        for (const auto& q : occ) best = std::min(best, (q - i).squaredNorm());
        const float e = g.field.SquaredVoxels(g.w.Storage(i));
        if (best < truncation_vox * truncation_vox) {
          ASSERT_EQ(e, static_cast<float>(best)) << i.transpose();
          ++*checked_below;
        } else {
          ASSERT_TRUE(std::isinf(e)) << i.transpose();
        }
      }
}

TEST(DistanceFieldTest, BareFieldEqualsBruteForceWhileTheWindowMoves) {
  std::mt19937_64 rng(21);
  std::uniform_int_distribution<int> shift(-5, 5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  int checked_below = 0;
  for (const double truncation_vox : {2.5, 4.5, 6.67}) {
    Grid g(4, truncation_vox);
    g.w.origin = Eigen::Vector3i(-7, 3, 100);
    for (int step = 0; step < 12; ++step) {
      // random changes (some steps many, handled block-wise), then a move
      const int changes = step % 4 == 0 ? 400 : 6;
      std::uniform_int_distribution<int> cell(0, g.w.n - 1);
      for (int k = 0; k < changes; ++k)
        g.Set(g.w.origin + Eigen::Vector3i(cell(rng), cell(rng), cell(rng)), u(rng) < 0.6);
      g.field.Update(g.w, g.View());
      ExpectGridMatchesBruteForce(g, truncation_vox, &checked_below);
      g.Shift(Eigen::Vector3i(shift(rng), shift(rng), shift(rng)));
      g.field.Update(g.w, g.View());
      ExpectGridMatchesBruteForce(g, truncation_vox, &checked_below);
    }
  }
  EXPECT_GT(checked_below, 10000);
}

TEST(DistanceFieldTest, EqualsBruteForceOnRandomGrids) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> pos(-50.0, 50.0);
  const double densities[] = {0.001, 0.005, 0.02, 0.08, 0.3};
  int checked_below = 0;
  const int trials = asaa::testing::Trials(200);
  for (int trial = 0; trial < trials; ++trial) {
    LocalMap map(SmallParams(&rng));
    map.Recenter({pos(rng), pos(rng), pos(rng)});
    FillRandom(&map, densities[trial % 5], &rng);
    map.UpdateDistanceField();
    ExpectMatchesBruteForce(map, &checked_below);
  }
  EXPECT_GT(checked_below, 500 * trials);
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

TEST(DistanceFieldTest, IncrementalUpdateEqualsFullRecomputeWhileFlying) {
  // depth frames from a camera flying and turning, the map recentred each
  // frame (shifts of one or more voxels on every axis), a pedestrian box
  // clearing what it covers: after each update the field is that of a full
  // recomputation
  for (const double truncation : {0.8, 0.35}) {
    MapParams p;
    p.size_log2 = 5;
    p.truncation_m = truncation;
    LocalMap map(p);
    for (int k = 0; k < 40; ++k) {
      const double t = 0.1 * k;
      Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
      T_WC.linear() = Eigen::AngleAxisd(0.8 * std::sin(1.7 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T_WC.translation() = Eigen::Vector3d(-1.0 + 0.9 * t, 0.6 * std::sin(t), 1.2 + 0.3 * std::sin(2.3 * t));
      const Eigen::AlignedBox3d ped(Eigen::Vector3d(2.0 + 0.2 * k, -0.3, 0.0), Eigen::Vector3d(2.6 + 0.2 * k, 0.3, 1.8));
      map.Recenter(T_WC.translation());
      map.InsertDepth(RenderBoxes(T_WC), T_WC, {ped});
      LocalMap full = map;
      map.UpdateDistanceField();
      full.RecomputeDistanceField();
      ExpectSameField(map, full);
    }
  }
}

TEST(DistanceFieldTest, UpdatesAfterSeveralFramesEqualOneAfterEachFrame) {
  // the pipeline brings the field up to date when the planner reads it (20 Hz)
  // while frames come at 30 Hz: several frames' changes and window moves
  // (up to several voxels on every axis) between two updates; at each of them
  // the field is that of a map updated after every frame, and of a full
  // recomputation; reading a map with changes pending (no update called) reads
  // the same
  for (const double truncation : {0.8, 0.35}) {
    MapParams p;
    p.size_log2 = 5;
    p.truncation_m = truncation;
    LocalMap each(p), lazy(p), read(p);
    const int gaps[] = {1, 2, 1, 3, 2, 5, 1, 4, 2, 2, 3};
    int next = 0, g = 0, compared = 0;
    for (int k = 0; k < 48; ++k) {
      const double t = 0.1 * k;
      // a fast stretch in the middle: shifts of several voxels a frame
      const double x = k < 16 ? 0.9 * t : (k < 32 ? 1.44 + 4.0 * (t - 1.6) : 7.84 + 0.9 * (t - 3.2));
      Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
      T_WC.linear() = Eigen::AngleAxisd(0.8 * std::sin(1.7 * t), Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T_WC.translation() = Eigen::Vector3d(-1.0 + x, 0.6 * std::sin(2.0 * t), 1.2 + 0.5 * std::sin(2.3 * t));
      const Eigen::AlignedBox3d ped(Eigen::Vector3d(2.0 + 0.2 * k, -0.3, 0.0), Eigen::Vector3d(2.6 + 0.2 * k, 0.3, 1.8));
      const DepthImage depth = RenderBoxes(T_WC);
      for (LocalMap* m : {&each, &lazy, &read}) {
        m->Recenter(T_WC.translation());
        m->InsertDepth(depth, T_WC, {ped});
      }
      each.UpdateDistanceField();
      if (k != next) continue;
      next += gaps[g++ % std::size(gaps)];
      lazy.UpdateDistanceField();
      LocalMap full = lazy;
      full.RecomputeDistanceField();
      ExpectSameField(lazy, each);
      ExpectSameField(lazy, full);
      ExpectSameField(read, each);  // read without an update: brought up to date by the read
      ++compared;
    }
    EXPECT_GE(compared, 18);
  }
}

TEST(DistanceFieldTest, IncrementalUpdateEqualsFullRecomputeAfterManyChanges) {
  // many additions and removals between updates (each handled block-wise),
  // voxels that flip twice, and a few of each (handled one by one)
  std::mt19937_64 rng(14);
  MapParams p;
  p.size_log2 = 5;
  LocalMap map(p);
  map.Recenter({0.3, -0.2, 0.1});
  std::uniform_int_distribution<int> cell(0, map.Size() - 1);
  auto random_voxel = [&] {
    const int x = cell(rng), y = cell(rng), z = cell(rng);
    const Eigen::Vector3i o = map.OriginIndex();
    return Eigen::Vector3i(o.x() + x, o.y() + y, o.z() + z);
  };
  for (const int changes : {2000, 700, 600, 200, 100, 30, 3}) {
    for (int k = 0; k < changes; ++k) map.SetOccupied(map.CentreOf(random_voxel()), k % 3 != 0);
    for (int k = 0; k < changes / 10; ++k) {  // flip twice
      const Eigen::Vector3d c = map.CentreOf(random_voxel());
      const bool was = map.IsOccupied(c);
      map.SetOccupied(c, !was);
      map.SetOccupied(c, was);
    }
    LocalMap full = map;
    map.UpdateDistanceField();
    full.RecomputeDistanceField();
    ExpectSameField(map, full);
    // then clear most of them again
    std::vector<Eigen::Vector3i> occ = OccupiedIndices(map);
    for (size_t k = 0; k < occ.size(); k += 2) map.SetOccupied(map.CentreOf(occ[k]), false);
    full = map;
    map.UpdateDistanceField();
    full.RecomputeDistanceField();
    ExpectSameField(map, full);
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
