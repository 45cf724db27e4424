#pragma once
// Truncated Euclidean distance field of a ring-buffer occupancy grid (Sec.
// III-E, the ESDF of the local map). It holds, per voxel, the squared distance
// (voxels^2) from its centre to the nearest occupied voxel centre, exact and
// truncated, and is kept up to date from the occupancy changes noted since
// the last update: a voxel that became occupied lowers the field within reach
// directly; one that became free (or left the grid) has the blocks of 4^3
// voxels that had it as their nearest recomputed, as have the voxels entering
// the grid next to occupied ones; a recomputation is separable (a binary scan
// along z, then min-plus passes along y and x over the offsets below the
// truncation), so the field equals a full recomputation bit for bit, however
// many changes and window moves are noted between two updates.

#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>

#include "core/map/voxel_window.hpp"

namespace asaa::core {

/// Read-only view of an occupancy grid: log-odds per storage slot (N^3),
/// occupied above threshold.
struct OccupancyView {
  const float* log_odds = nullptr;  // (N^3), storage order
  float threshold = 0.f;            // occupied above this (-)
  [[nodiscard]] bool Occupied(size_t s) const { return log_odds[s] > threshold; }
};

/// Incremental truncated squared-distance field over a VoxelWindow; a copyable value type.
class DistanceField {
 public:
  /// Field of a grid of 2^size_log2 voxels per axis, truncated at
  /// truncation_vox voxels (> 0).
  DistanceField(int size_log2, double truncation_vox);

  /// Voxel index i became occupied (or free, or left the grid).
  void NoteChange(const Eigen::Vector3i& i, bool occupied);
  /// The field over the index box b is to be recomputed.
  void NoteStale(const VoxelBox& b);
  /// The next update recomputes the whole field.
  void MarkAllDirty();
  /// Every voxel at the cap, nothing pending.
  void Clear();
  /// Voxel slot s at the cap (it left the grid; see NoteEntering).
  void ClearSlot(size_t s) { edt2_[s] = kInf; }
  /// After the window moved by shift (voxels) to w: the entering voxels within
  /// reach of an occupied voxel of w are to be recomputed.
  void NoteEntering(const VoxelWindow& w, const Eigen::Vector3i& shift, const OccupancyView& occ);
  /// Bring the field of window w up to date with occupancy occ.
  void Update(const VoxelWindow& w, const OccupancyView& occ);
  /// Changes are noted that the next Update applies.
  [[nodiscard]] bool Pending() const { return all_dirty_ || !added_.empty() || !removed_.empty() || !stale_.empty(); }

  /// Squared distance (voxels^2) at storage slot s; +inf at the truncation.
  [[nodiscard]] float SquaredVoxels(size_t s) const { return edt2_[s]; }
  /// The truncation squared (voxels^2).
  [[nodiscard]] float Truncation2() const { return trunc2_vox_; }

 private:
  static constexpr float kInf = std::numeric_limits<float>::infinity();
  static constexpr int kBlockLog2 = 2;  // field blocks of kBlock^3 voxels
  static constexpr int kBlock = 1 << kBlockLog2;
  static constexpr size_t kMaxChanges = size_t{1} << 16;  // beyond: recompute the whole field
  // beyond: recompute the blocks within reach of each change (on street frames,
  // hundreds of changes a frame, recomputing is the cheaper from ~30 on:
  // bench_map_street FieldOnly ~10% faster at 32 than at 128, 512 ~50% slower)
  static constexpr size_t kMaxDirect = 32;

  // block boxes (lo, hi inclusive) of one recomputation: the output blocks,
  // those the y pass computes (grown along x), those the z pass computes
  // (grown along y)
  struct Plan {
    Eigen::Vector3i olo, ohi, ylo, yhi, zlo, zhi;
  };

  void MarkBox(const VoxelWindow& w, const VoxelBox& b);
  void MarkFreed(const VoxelWindow& w, const OccupancyView& occ);
  void LowerAdded(const VoxelWindow& w, const OccupancyView& occ);
  [[nodiscard]] bool PlanBlocks(Plan* plan);
  void PassZ(const VoxelWindow& w, const OccupancyView& occ, const Plan& plan);
  void PassY(const Plan& plan);
  void PassX(const VoxelWindow& w, const Plan& plan);

  // parameters and derived constants
  int log2_ = 6;
  int n_ = 64;
  int nb_ = 16;               // blocks per axis
  int reach_vox_ = 6;         // largest offset d with d^2 < trunc2_vox_: reach of the field (voxels)
  std::vector<int> reach_x_;  // (2 reach^2 + 2 reach + 1) per dy^2 + dz^2: largest |dx| within reach
  std::vector<float> sq_;     // (2 reach + 1) d^2 for d in [-reach, reach]
  float trunc2_vox_ = 44.f;   // (truncation / res)^2 (voxels^2)

  // state
  std::vector<float> edt2_;               // (N^3), squared distance (voxels^2), +inf beyond truncation
  std::vector<Eigen::Vector3i> added_;    // voxels that became occupied since the last update
  std::vector<Eigen::Vector3i> removed_;  // voxels that became free (or left the grid) since then
  std::vector<VoxelBox> stale_;           // index boxes whose field is to be recomputed
  bool all_dirty_ = false;                // the whole field is stale (too many changes)

  // scratch, reused between calls
  bool any_block_ = false;                 // a block is marked in block_out_
  std::vector<float> pass_z_, pass_y_;     // ((N + 2 reach)^2 x N) results of the z and y passes,
                                           // window-relative, x fastest, +inf padding in x and y
  std::vector<uint8_t> block_out_, block_y_, block_z_;  // ((N / kBlock)^3) blocks each pass computes
  std::vector<float> row_acc_;             // (N) one row of a pass
  std::vector<int> off_y_, off_z_;         // (N) storage offsets of window-relative indices
};

}  // namespace asaa::core
