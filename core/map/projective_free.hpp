#pragma once
// Projective free space for LocalMap::InsertDepth (map.free_space
// "projective"): instead of walking a ray per end voxel, every voxel of the
// map window inside the camera's view frustum and within max range is
// projected into the depth image once and flagged free when its centre lies
// before every surface of its pixel block. The window is walked in rows along
// x, where the camera-frame coordinates of the voxel centres are affine in x
// (one add per coordinate and one division per voxel); each row is clipped
// analytically to the x interval in front of the camera, inside the image's
// four frustum planes and inside the range sphere. The depths are read from a
// bound image at the map's pixel stride: per stride x stride block, the least
// depth up to which its pixels' rays free space (BackProjection::RowFreeDepths).
// Against the rays: a voxel whose centre is out of view (a ray near the image
// border or the camera may cross it) or projects into a block with a pixel
// without a ray (no depth, too close, a hit in an exclusion box) is not
// freed, nor one whose centre lies within the margin before a surface; a
// voxel in view whose centre no ray crosses is.

#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/map/backprojection.hpp"
#include "core/map/ray_walk.hpp"
#include "core/map/voxel_window.hpp"
#include "core/messages.hpp"

namespace asaa::core {

/// The projective free-space rule; scratch reused between frames.
class ProjectiveFree {
 public:
  /// Voxels of resolution_m (m) within max_range_m (m) of the camera, the
  /// depth read per pixel_stride x pixel_stride block. A hit frees space up
  /// to its depth less half a voxel diagonal (sqrt(3)/2 resolution_m), so no
  /// voxel a surface point of its block lies in is freed.
  ProjectiveFree(double max_range_m, double resolution_m, int pixel_stride);

  /// Flags kRayFree (in rays, growing rays->lo, hi) on every voxel of win
  /// whose centre is in front of the camera at T_WC (C: FLU, x optical),
  /// projects inside the image of intrinsics K, lies within max range of the
  /// camera and before the block's bound (optical depth). projection must
  /// have begun this frame (BackProjection::BeginFrame).
  void FlagFree(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC, const VoxelWindow& win,
                BackProjection* projection, RayFlags* rays);
  /// Voxels projected by the last FlagFree (inside the clipped rows).
  [[nodiscard]] std::size_t LastTested() const { return last_tested_; }
  /// The hit margin (m): a voxel centre must lie this much before a surface.
  [[nodiscard]] double HitMargin() const { return hit_margin_m_; }

 private:
  void BuildBounds(const CameraIntrinsics& K, BackProjection* projection);

  // parameters and derived constants
  double max_range_m_;
  double resolution_m_;
  int stride_;
  double hit_margin_m_;

  // this frame's
  int cells_w_ = 0, cells_h_ = 0;  // bound image size: ceil(width / stride) x ceil(height / stride)
  std::vector<float> bound_;       // (cells_h x cells_w) least free depth of each block (m)
  std::vector<float> row_;         // (width) one pixel row's free depths (m)
  std::size_t last_tested_ = 0;
};

}  // namespace asaa::core
