#pragma once
// The index box of an egocentric ring-buffer voxel grid (ewok-style): voxel
// index i = floor(p / res) per axis; the grid covers [origin, origin + N)
// with N = 2^log2; a voxel is stored at (i & (N - 1)) per axis, x fastest,
// so moving the origin moves no memory.

#include <cstddef>

#include <Eigen/Core>

namespace asaa::core {

/// floor(x) without a libm call (x within int range).
inline int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - static_cast<int>(x < static_cast<double>(i));  // branch free: the sign varies a lot
}

/// Inclusive voxel index box; empty when lo > hi on any axis.
struct VoxelBox {
  Eigen::Vector3i lo{1, 1, 1};
  Eigen::Vector3i hi{0, 0, 0};
  [[nodiscard]] bool Empty() const { return (lo.array() > hi.array()).any(); }
};

/// Size and origin of a ring-buffer grid, and its index arithmetic.
struct VoxelWindow {
  int log2 = 6;   // voxels per axis = 2^log2
  int n = 64;     // voxels per axis
  int mask = 63;  // n - 1
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();  // index of the lowest-corner voxel

  VoxelWindow() = default;
  explicit VoxelWindow(int size_log2) : log2(size_log2), n(1 << size_log2), mask((1 << size_log2) - 1) {}

  /// Voxels in the grid (N^3).
  [[nodiscard]] size_t Cells() const { return size_t{1} << (3 * log2); }
  /// Highest index inside.
  [[nodiscard]] Eigen::Vector3i Hi() const { return origin + Eigen::Vector3i::Constant(n - 1); }
  /// Storage slot of voxel index (ix, iy, iz).
  [[nodiscard]] size_t Storage(int ix, int iy, int iz) const {
    return static_cast<size_t>(ix & mask) | (static_cast<size_t>(iy & mask) << log2) |
           (static_cast<size_t>(iz & mask) << (2 * log2));
  }
  [[nodiscard]] size_t Storage(const Eigen::Vector3i& i) const { return Storage(i.x(), i.y(), i.z()); }
  /// Window-relative slot (x fastest, no wrap) of voxel index i inside.
  [[nodiscard]] size_t Relative(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i r = i - origin;
    return static_cast<size_t>(r.x()) | (static_cast<size_t>(r.y()) << log2) |
           (static_cast<size_t>(r.z()) << (2 * log2));
  }
  /// True when voxel index i is inside.
  [[nodiscard]] bool ContainsIndex(const Eigen::Vector3i& i) const {
    const Eigen::Vector3i r = i - origin;
    return static_cast<unsigned>(r.x()) < static_cast<unsigned>(n) &&
           static_cast<unsigned>(r.y()) < static_cast<unsigned>(n) &&
           static_cast<unsigned>(r.z()) < static_cast<unsigned>(n);
  }
  /// Voxel index stored at slot s.
  [[nodiscard]] Eigen::Vector3i IndexOfStorage(size_t s) const {
    const int sx = static_cast<int>(s) & mask;
    const int sy = static_cast<int>(s >> log2) & mask;
    const int sz = static_cast<int>(s >> (2 * log2));
    return {origin.x() + ((sx - origin.x()) & mask), origin.y() + ((sy - origin.y()) & mask),
            origin.z() + ((sz - origin.z()) & mask)};
  }
};

}  // namespace asaa::core
