#pragma once
// The ray walks of LocalMap::InsertDepth: the voxels a ray from the camera to
// an end voxel crosses, flagged free for the frame (its end voxel a hit),
// walked from the end toward the camera, either every voxel the segment
// crosses (3-D DDA, Amanatides-Woo) or one per step of its longest axis (3-D
// Bresenham, the authors' ewok insertFreeBresenham3D).

#include <algorithm>
#include <array>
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

/// The voxels one frame's rays crossed and ended in.
struct RayFlags {
  std::vector<uint8_t> flags;  // (N^3) window-relative (x fastest, no wrap): kRayFree, kRayHit bits
  Eigen::Vector3i lo = Eigen::Vector3i::Zero();  // window-relative box of the voxels flagged this frame
  Eigen::Vector3i hi = Eigen::Vector3i::Zero();  // (inclusive; empty when lo > hi)
};

/// The line parameter past which the ray from s_vox (voxel units) to the
/// centre of voxel `end` is within merge_vox voxels of s_vox (1 at s_vox, 0
/// at the centre); 1 (never) when merge_vox is 0.
[[nodiscard]] inline double MergeTau(const Eigen::Vector3d& s_vox, const Eigen::Vector3i& end, double merge_vox) {
  const double len = ((end.cast<double>().array() + 0.5).matrix() - s_vox).norm();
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

}  // namespace asaa::core
