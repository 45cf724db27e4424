#pragma once
// Back-projection of a depth frame into end voxel keys (core/map/end_voxels.hpp)
// for LocalMap::InsertDepth: per-column and per-pixel tables of the pixels'
// rays, the pixel rectangles the exclusion boxes can be seen in, and the
// keys of whole image rows, pixels on a grid of pixel_stride back-projected
// and those between two grid pixels with equal keys taken to share them.

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"

namespace asaa::core {

/// The end voxel keys of a depth frame's pixels, row by row; scratch reused
/// between frames.
class BackProjection {
 public:
  /// Points closer than min_range_m (m) are dropped, those beyond
  /// max_range_m (m) clipped to it (free space only), in voxels of
  /// resolution_m (m); pixels on a grid of pixel_stride are back-projected.
  BackProjection(double min_range_m, double max_range_m, double resolution_m, int pixel_stride);

  /// Prepares a frame taken from camera pose T_WC (C: FLU, x optical) whose
  /// points inside any of exclusion_W are dropped; depth and exclusion_W
  /// must outlive the calls for this frame.
  void BeginFrame(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                  const std::vector<Eigen::AlignedBox3d>& exclusion_W);
  /// The keys of grid row v (width): the grid columns and the last one
  /// back-projected, a column between two grid columns with equal keys
  /// given theirs, any other back-projected.
  void GridRowKeys(int v, uint64_t* keys);
  /// The keys of row v, between two grid rows with keys lo and hi (width
  /// each): the columns where those differ back-projected into mid, in
  /// column order (the others share the grid rows' keys); returns their count.
  [[nodiscard]] int BetweenRowKeys(int v, const uint64_t* lo, const uint64_t* hi, uint64_t* mid);
  /// How far along the optical axis the ray of each pixel of row v frees
  /// space (width values, m): a hit's depth less hit_margin_m (at least 0),
  /// a ray beyond max range the depth of its point at max range (no margin:
  /// free space only), 0 for a pixel without a ray (no depth, closer than
  /// min range, or a hit inside an exclusion box), as GridRowKeys drops them.
  void RowFreeDepths(int v, double hit_margin_m, float* free_depth_m);

 private:
  // an exclusion box, the pixel rectangle (inclusive) its hit points can lie
  // in and the range of their depths x_C (m)
  struct BoxRect {
    const Eigen::AlignedBox3d* box;
    int u0, u1, v0, v1;
    double x_lo, x_hi;
  };
  void PrepareColumns(const CameraIntrinsics& K, const Eigen::Matrix3d& R_WC);
  void PruneBoxes(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC,
                  const std::vector<Eigen::AlignedBox3d>& exclusion_W);
  struct RowKeyer;
  [[nodiscard]] RowKeyer Row(int v);

  // parameters and derived constants
  double max_range_m_;
  int stride_;
  double inv_res_;        // 1 / resolution (1/m)
  double min_r2_, max_r2_;  // squared min and max range (m^2)

  // this frame's
  const DepthImage* depth_ = nullptr;
  Eigen::Matrix3d R_WC_ = Eigen::Matrix3d::Identity();
  Eigen::Vector3d p_WC_ = Eigen::Vector3d::Zero();
  std::vector<double> col_x_, col_y_, col_z_;  // (width) per image column: a_u R_WC.col(1), see PrepareColumns
  std::vector<double> col_a2_;                 // (width) per image column: a_u^2
  std::vector<double> far_scale_;              // (height x width) per pixel: the depth at max range
  CameraIntrinsics far_k_;                     // the intrinsics far_scale_ is for
  std::vector<BoxRect> rects_;                 // see PruneBoxes

  // this row's
  std::vector<const BoxRect*> row_rects_;  // the rectangles holding the row
  std::vector<uint64_t> row_keys_;         // (width) the keys of a row between two grid rows
};

}  // namespace asaa::core
