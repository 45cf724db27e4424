#pragma once
// The planner's view of static obstacles: a distance query and whether a
// point has been observed free.

#include <Eigen/Core>

namespace asaa::core {

/// Distance from a point to the nearest static obstacle.
class StaticDistance {
 public:
  virtual ~StaticDistance() = default;
  /// Distance (m) at p_W, truncated at the field's truncation distance.
  /// Returns false when p_W lies outside the mapped volume (then *d is untouched).
  [[nodiscard]] virtual bool Distance(const Eigen::Vector3d& p_W, double* d) const = 0;
  /// True when p_W lies inside the mapped volume in a voxel observed free
  /// (never-seen space is not free; the authors' `isFree`).
  [[nodiscard]] virtual bool ObservedFree(const Eigen::Vector3d& p_W) const = 0;
};

}  // namespace asaa::core
