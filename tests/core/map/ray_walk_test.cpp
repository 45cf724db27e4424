// CastRaysDda (core/map/ray_walk.hpp) against CastRay one ray at a time in
// order, the definition: random frames of end voxels around a camera in the
// window, beyond it and at its border, with and without merging, walked four
// at a time (AVX2, where the CPU has it) and one at a time; the same voxels
// must be freed and hit, bit for bit.

#include "core/map/ray_walk.hpp"

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

// the free and hit bits per voxel of a frame's flags (and stamps)
std::vector<uint8_t> Outcome(const RayFlags& rays) {
  std::vector<uint8_t> out = rays.flags;
  if (rays.stamped)
    for (size_t i = 0; i < out.size(); ++i)
      if (rays.stamp[i] != kNoStamp) out[i] |= kRayFree;
  return out;
}

RayFlags Empty(const VoxelWindow& win) {
  RayFlags r;
  r.flags.assign(win.Cells(), 0);
  r.lo = Eigen::Vector3i::Constant(win.n);
  r.hi = Eigen::Vector3i::Constant(-1);
  return r;
}

// the tests' window, off the origin, and a camera drawn inside it (voxels)
VoxelWindow TestWindow() {
  VoxelWindow win(6);
  win.origin = Eigen::Vector3i(-30, -35, -20);
  return win;
}
Eigen::Vector3d CameraIn(std::mt19937_64* rng) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const double x = unit(*rng) * 20.0 - 8.0, y = unit(*rng) * 20.0 - 12.0, z = unit(*rng) * 10.0 - 3.0;
  return {x, y, z};
}

TEST(CastRaysDda, FreesAndHitsExactlyWhatCastRayDoesRayByRayInOrder) {
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const VoxelWindow win = TestWindow();
  size_t freed = 0, stopped_early = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const Eigen::Vector3d s = CameraIn(&rng);
    const double reach = trial % 3 == 0 ? 60.0 : 42.0;  // some ends far beyond the window
    const double merge_vox = trial % 4 == 0 ? 0.0 : 2.0 + 10.0 * unit(rng);
    std::vector<RayEnd> ends;
    const int n = 200 + static_cast<int>(rng() % 3000);
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      if (k % 7 == 0) d.z() = 0.0;  // axis-parallel and degenerate directions
      if (k % 11 == 0) d.y() = 0.0;
      const double len = reach * unit(rng);
      const Eigen::Vector3d p = s + len * d.normalized();
      ends.push_back({Eigen::Vector3i(FloorToInt(p.x()), FloorToInt(p.y()), FloorToInt(p.z())), unit(rng) < 0.8});
      if (k % 5 == 0) ends.push_back(ends[static_cast<size_t>(rng() % ends.size())]);  // repeated ends
    }
    RayFlags want = Empty(win);
    for (const RayEnd& r : ends) CastRay(win, RayWalk::kDda, s, r.end, r.hit, MergeTau(s, r.end, merge_vox), &want);
    for (const bool scalar : {false, true}) {
      RayFlags got = Empty(win);
      RayScratch scratch;
      scratch.scalar = scalar;
      CastRaysDda(win, s, ends, merge_vox, &got, &scratch);
      ASSERT_TRUE(got.stamped);
      ASSERT_EQ(Outcome(got), want.flags) << "trial " << trial << (scalar ? " scalar" : " vector");
      EXPECT_EQ(got.lo, want.lo);
      EXPECT_EQ(got.hi, want.hi);
    }
    for (const uint8_t f : want.flags) freed += (f & kRayFree) != 0;
    // merging stops walks early: without it more voxels are freed
    if (merge_vox > 0.0) {
      RayFlags all = Empty(win);
      for (const RayEnd& r : ends) CastRay(win, RayWalk::kDda, s, r.end, r.hit, 1.0, &all);
      size_t a = 0, m = 0;
      for (size_t i = 0; i < all.flags.size(); ++i) {
        a += (all.flags[i] & kRayFree) != 0;
        m += (want.flags[i] & kRayFree) != 0;
      }
      stopped_early += a > m;
    }
  }
  EXPECT_GT(freed, 200000u);
  EXPECT_GT(stopped_early, 20u);
}

// every field of two walks
void ExpectSameWalk(const DdaState& a, const DdaState& b, const std::string& where) {
  for (int k = 0; k < 3; ++k) {
    ASSERT_EQ(a.u[k], b.u[k]) << where << " axis " << k;
    ASSERT_EQ(a.d[k], b.d[k]) << where << " axis " << k;
    ASSERT_EQ(a.l[k], b.l[k]) << where << " axis " << k;
    ASSERT_EQ(a.inc[k], b.inc[k]) << where << " axis " << k;
  }
  ASSERT_EQ(a.st, b.st) << where;
  ASSERT_EQ(a.steps, b.steps) << where;
  ASSERT_EQ(a.merge_fix, b.merge_fix) << where;
}

TEST(SetupDdaWalks, FourAtATimeGivesTheWalksOfOneAtATime) {
  // cameras inside the window, on its faces and outside it; ends inside,
  // beyond and on the window's border, on the camera's voxel, along axes and
  // nearly so; odd counts (the tail); merge ranges from 0 to 12 voxels
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const VoxelWindow win = TestWindow();
  size_t walks = 0, clipped = 0;
  for (int trial = 0; trial < 120; ++trial) {
    Eigen::Vector3d s = CameraIn(&rng);
    if (trial % 5 == 1) s.x() = win.origin.x() - 3.0 * unit(rng);  // outside
    if (trial % 5 == 2) s.y() = static_cast<double>(win.origin.y() + win.n);  // on the far face: outside
    if (trial % 5 == 3) s.z() = static_cast<double>(win.origin.z());  // on the near face: inside
    const double merge_vox = trial % 4 == 0 ? 0.0 : 12.0 * unit(rng);
    std::vector<RayEnd> ends;
    const int n = 1 + static_cast<int>(rng() % 900);
    for (int k = 0; k < n; ++k) {
      Eigen::Vector3d d(unit(rng) - 0.5, unit(rng) - 0.5, unit(rng) - 0.5);
      if (k % 7 == 0) d.z() = 0.0;
      if (k % 11 == 0) d.y() = 1e-14;
      if (k % 13 == 0) d.x() = 0.0;
      const double len = (trial % 3 == 0 ? 70.0 : 40.0) * unit(rng);
      Eigen::Vector3d p = s + len * d.normalized();
      if (k % 17 == 0) p = s;  // the camera's own voxel
      Eigen::Vector3i end(FloorToInt(p.x()), FloorToInt(p.y()), FloorToInt(p.z()));
      if (k % 19 == 0) end.x() = win.origin.x() + (k % 2 == 0 ? -1 : win.n);  // just outside the border
      ends.push_back({end, unit(rng) < 0.7});
    }
    RayFlags want = Empty(win), got = Empty(win);
    RayScratch one, four;
    one.scalar = true;
    SetupDdaWalks(win, s, ends, merge_vox, &want, &one);
    SetupDdaWalks(win, s, ends, merge_vox, &got, &four);
    const std::string where = "trial " + std::to_string(trial);
    ASSERT_EQ(four.index, one.index) << where;
    for (size_t j = 0; j < one.walks.size(); ++j)
      ExpectSameWalk(four.walks[j], one.walks[j], where + " walk " + std::to_string(j));
    ASSERT_EQ(got.flags, want.flags) << where;
    ASSERT_EQ(got.stamp, want.stamp) << where;
    EXPECT_EQ(got.lo, want.lo) << where;
    EXPECT_EQ(got.hi, want.hi) << where;
    walks += one.walks.size();
    clipped += ends.size() - one.walks.size();
  }
  EXPECT_GT(walks, 30000u);
  EXPECT_GT(clipped, 1000u);  // rays with no segment in the window were met
}

TEST(CastRaysDda, AFrameOfMoreRaysThanStampsGoesRayByRay) {
  VoxelWindow win(6);
  const Eigen::Vector3d s(32.5, 32.5, 32.5);
  std::vector<RayEnd> ends;
  for (int k = 0; k < 70000; ++k) ends.push_back({Eigen::Vector3i(k % 64, (k / 64) % 64, (k / 4096) % 64), true});
  RayFlags want = Empty(win), got = Empty(win);
  for (const RayEnd& r : ends) CastRay(win, RayWalk::kDda, s, r.end, r.hit, MergeTau(s, r.end, 4.0), &want);
  RayScratch scratch;
  CastRaysDda(win, s, ends, 4.0, &got, &scratch);
  EXPECT_FALSE(got.stamped);
  EXPECT_EQ(got.flags, want.flags);
}

}  // namespace
}  // namespace asaa::core
