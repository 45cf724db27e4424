#pragma once
// For the map's tests and benchmarks: a depth image of axis-aligned boxes
// seen from camera pose T_WC (C: FLU, x optical), by slab ray casts through
// each pixel centre; a walk over every voxel of a map's window.

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include <Eigen/Geometry>

#include "core/map/local_map.hpp"
#include "core/messages.hpp"
#include "core/units.hpp"

namespace asaa::core::testing {

/// f(i) for every voxel index i of the map's window, x fastest.
template <class F>
void ForEachWindowVoxel(const LocalMap& map, F&& f) {
  const Eigen::Vector3i o = map.OriginIndex();
  const int n = map.Size();
  for (int z = 0; z < n; ++z)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) f(Eigen::Vector3i(o + Eigen::Vector3i(x, y, z)));
}

/// A depth image with every pixel at depth_fn(u, v) (m).
template <typename F>
DepthImage MakeDepth(int w, int h, double hfov_rad, F depth_fn) {
  DepthImage img;
  img.K = CameraIntrinsics::FromFov(w, h, hfov_rad);
  img.depth_m.resize(static_cast<size_t>(w) * h);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) img.depth_m[static_cast<size_t>(v) * w + u] = static_cast<float>(depth_fn(u, v));
  return img;
}

/// Pixels whose nearest hit is at or beyond max_depth_m stay 0 (no return).
inline DepthImage RenderAxisBoxes(const std::vector<Eigen::AlignedBox3d>& boxes,
                                  const Eigen::Isometry3d& T_WC, int w, int h, double hfov_rad,
                                  double max_depth_m = std::numeric_limits<double>::infinity()) {
  DepthImage img;
  img.K = CameraIntrinsics::FromFov(w, h, hfov_rad);
  img.depth_m.assign(static_cast<size_t>(w) * h, 0.f);
  const Eigen::Vector3d o = T_WC.translation();
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      const Eigen::Vector3d dir = T_WC.linear() * img.K.BackProject(u + 0.5, v + 0.5, 1.0);  // x_C = 1
      double best = std::numeric_limits<double>::infinity();
      for (const auto& b : boxes) {
        double t0 = 0.0, t1 = best;
        for (int a = 0; a < 3; ++a) {
          double ta = (b.min()[a] - o[a]) / dir[a], tb = (b.max()[a] - o[a]) / dir[a];
          if (ta > tb) std::swap(ta, tb);
          t0 = std::max(t0, ta);
          t1 = std::min(t1, tb);
        }
        if (t0 <= t1) best = std::min(best, t0);
      }
      if (std::isfinite(best) && best < max_depth_m)
        img.depth_m[static_cast<size_t>(v) * w + u] = static_cast<float>(best);
    }
  return img;
}

/// Camera k of a flight along that street at 30 Hz, the head sweeping.
inline Eigen::Isometry3d StreetFlightPose(int k) {
  const double t = k / 30.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = (Eigen::AngleAxisd(0.9 * std::sin(1.3 * t), Eigen::Vector3d::UnitZ()) *
                Eigen::AngleAxisd(0.1 + 0.05 * std::sin(2.0 * t), Eigen::Vector3d::UnitY()))
                   .toRotationMatrix();
  T.translation() = Eigen::Vector3d(-1.0 + 1.5 * t, 0.4 * std::sin(0.4 * t), 1.5 + 0.1 * std::sin(t));
  return T;
}

/// A street-like scene of axis-aligned boxes seen from T_WC: a floor,
/// facades, a far wall beyond max range, boxes and a thin pole.
inline DepthImage RenderStreetBoxes(const Eigen::Isometry3d& T_WC, int w = 320, int h = 240,
                                    double hfov_rad = DegToRad(80.0)) {
  static const std::vector<Eigen::AlignedBox3d> boxes = {
      {Eigen::Vector3d(-20.0, -20.0, -0.3), Eigen::Vector3d(40.0, 20.0, 0.0)},  // floor
      {Eigen::Vector3d(-20.0, 3.0, 0.0), Eigen::Vector3d(40.0, 3.5, 6.0)},     // facade left
      {Eigen::Vector3d(-20.0, -3.6, 0.0), Eigen::Vector3d(40.0, -3.1, 6.0)},   // facade right
      {Eigen::Vector3d(12.0, -20.0, 0.0), Eigen::Vector3d(12.5, 20.0, 6.0)},   // far wall
      {Eigen::Vector3d(2.5, -1.2, 0.0), Eigen::Vector3d(3.1, -0.5, 1.1)},      // boxes
      {Eigen::Vector3d(3.6, 0.6, 0.0), Eigen::Vector3d(4.4, 1.5, 1.7)},
      {Eigen::Vector3d(5.0, -0.2, 0.0), Eigen::Vector3d(5.6, 0.3, 0.9)},
      {Eigen::Vector3d(1.8, 0.9, 0.0), Eigen::Vector3d(1.85, 0.95, 2.5)},  // pole
  };
  return RenderAxisBoxes(boxes, T_WC, w, h, hfov_rad, 30.0);
}

}  // namespace asaa::core::testing
