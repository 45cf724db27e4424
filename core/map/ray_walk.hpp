#pragma once
// The ray walks of LocalMap::InsertDepth: the voxels a ray from the camera to
// an end voxel crosses, flagged free for the frame (its end voxel a hit),
// walked from the end toward the camera, either every voxel the segment
// crosses (3-D DDA, Amanatides-Woo) or one per step of its longest axis (3-D
// Bresenham, the authors' ewok insertFreeBresenham3D).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "core/map/voxel_window.hpp"

namespace asaa::core {

/// Which voxels a ray frees (MapParams::ray_walk).
enum class RayWalk { kDda, kBresenham };
constexpr std::array<const char*, 2> EnumNames(RayWalk) { return {"dda", "bresenham"}; }

/// Bits of a voxel's flag in RayFlags.
constexpr uint8_t kRayFree = 1, kRayHit = 2;

/// No ray freed the voxel (RayFlags::stamp).
constexpr uint16_t kNoStamp = 0xffff;

/// The voxels one frame's rays crossed and ended in.
struct RayFlags {
  std::vector<uint8_t> flags;  // (N^3) window-relative (x fastest, no wrap): kRayFree, kRayHit bits
  // with `stamped`, also free: (N^3, or empty) the first ray (index in the
  // frame) that freed each voxel, kNoStamp for none (CastRaysDda)
  std::vector<uint16_t> stamp;
  bool stamped = false;
  Eigen::Vector3i lo = Eigen::Vector3i::Zero();  // window-relative box of the voxels flagged this frame
  Eigen::Vector3i hi = Eigen::Vector3i::Zero();  // (inclusive; empty when lo > hi)
};

/// One end voxel of a frame's rays and whether a hit ended in it.
struct RayEnd {
  Eigen::Vector3i end;
  bool hit;
};

/// A DDA walk's state (see ray_walk.cpp): crossings in fixed point.
struct DdaState {
  int64_t u[3];       // next crossing per axis
  int64_t d[3];       // between crossings
  int64_t l[3];       // last crossing
  ptrdiff_t inc[3];   // window-relative index increment of one step along each axis
  size_t st;          // window-relative index of the voxel walked last
  int steps;          // steps left
  int64_t merge_fix;  // the merge line parameter (see CastRay) in fixed point
};

/// Scratch of CastRaysDda, reused between frames.
struct RayScratch {
  std::vector<DdaState> walks;
  std::vector<uint16_t> index;  // each walk's ray (index in the frame)
  bool scalar = false;          // walk one ray at a time even where the CPU has AVX2 (tests)
};

/// The line parameter past which the ray from s_vox (voxel units) to the
/// centre of voxel `end` is within merge_vox voxels of s_vox (1 at s_vox, 0
/// at the centre); 1 (never) when merge_vox is 0.
[[nodiscard]] inline double MergeTau(const Eigen::Vector3d& s_vox, const Eigen::Vector3i& end, double merge_vox) {
  const Eigen::Vector3d d = (end.cast<double>().array() + 0.5).matrix() - s_vox;
  // the sum in this order (as the ray set-up's four lanes take it)
  const double len = std::sqrt(d.x() * d.x() + (d.y() * d.y() + d.z() * d.z()));
  return merge_vox > 0.0 ? std::max(0.0, 1.0 - merge_vox / std::max(len, 1e-9)) : 1.0;
}

/// Walks the voxels of the segment from s (voxel units) to the centre of
/// voxel `end`, clipped to window win, from the far end toward s: flags the
/// far voxel as a hit (when `hit` and it is `end`) or free, every other one
/// free, and grows rays->lo, hi over them; with merge_tau < 1 the walk stops
/// at the first voxel already freed this frame that it enters past line
/// parameter merge_tau (see MergeTau).
void CastRay(const VoxelWindow& win, RayWalk walk, const Eigen::Vector3d& s, const Eigen::Vector3i& end, bool hit,
             double merge_tau, RayFlags* rays);

/// CastRaysDda's set-up (frames of fewer than 65,535 rays): the walks of the
/// rays with a segment in the window, in order, into scratch->walks (their
/// rays into scratch->index), each far voxel flagged a hit or stamped free,
/// the box grown over them (rays->stamped set). Four rays at a time where the
/// CPU has AVX2 (scratch->scalar: one at a time), the same walks bit for bit.
void SetupDdaWalks(const VoxelWindow& win, const Eigen::Vector3d& s, const std::vector<RayEnd>& ends,
                   double merge_vox, RayFlags* rays, RayScratch* scratch);

/// CastRay(win, kDda, s, r.end, r.hit, MergeTau(s, r.end, merge_vox), rays)
/// for each r of ends in order, with the same voxels freed and hit, bit for
/// bit, the freed ones recorded in rays->stamp (rays->stamped set; frames of
/// 65,535 rays or more go one ray at a time into rays->flags). As a ray's
/// walk reads the frame's free voxels only past its merge point, every walk
/// goes up to it first, in any order and four at a time where the CPU has
/// AVX2 (each voxel stamped with the first ray that freed it), then past it
/// in order, stopping at a voxel stamped by an earlier ray.
void CastRaysDda(const VoxelWindow& win, const Eigen::Vector3d& s, const std::vector<RayEnd>& ends,
                 double merge_vox, RayFlags* rays, RayScratch* scratch);

}  // namespace asaa::core
