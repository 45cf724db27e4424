#include "core/map/projective_free.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>

namespace asaa::core {

namespace {

// a voxel centre nearer the camera plane than this is not projected (m)
constexpr double kMinDepth = 1e-3;

// the real interval [*lo, *hi] of t cut down to alpha + beta t >= 0
void ClipLinear(double alpha, double beta, double* lo, double* hi) {
  if (beta > 0.0) {
    *lo = std::max(*lo, -alpha / beta);
  } else if (beta < 0.0) {
    *hi = std::min(*hi, -alpha / beta);
  } else if (!(alpha >= 0.0)) {
    *hi = -std::numeric_limits<double>::infinity();
  }
}

}  // namespace

ProjectiveFree::ProjectiveFree(double max_range_m, double resolution_m, int pixel_stride)
    : max_range_m_(max_range_m),
      resolution_m_(resolution_m),
      stride_(pixel_stride),
      hit_margin_m_(0.5 * std::sqrt(3.0) * resolution_m) {}

// bound_: per stride x stride block, the least depth up to which its pixels'
// rays free space (0 when any pixel has no ray: a voxel is freed only before
// every surface of its block)
void ProjectiveFree::BuildBounds(const CameraIntrinsics& K, BackProjection* projection) {
  const int w_px = K.width, h_px = K.height, s = stride_;
  cells_w_ = (w_px + s - 1) / s;
  cells_h_ = (h_px + s - 1) / s;
  bound_.resize(static_cast<size_t>(cells_w_) * cells_h_);
  row_.resize(static_cast<size_t>(w_px));
  for (int v = 0; v < h_px; ++v) {
    projection->RowFreeDepths(v, hit_margin_m_, row_.data());
    float* cells = bound_.data() + static_cast<size_t>(v / s) * cells_w_;
    const bool first = v % s == 0;
    for (int c = 0; c < cells_w_; ++c) {
      const int u0 = c * s, u1 = std::min(u0 + s, w_px);
      float m = row_[u0];
      for (int u = u0 + 1; u < u1; ++u) m = std::min(m, row_[u]);
      cells[c] = first ? m : std::min(cells[c], m);
    }
  }
}

void ProjectiveFree::FlagFree(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC, const VoxelWindow& win,
                              BackProjection* projection, RayFlags* rays) {
  last_tested_ = 0;
  const bool finite_k = std::isfinite(K.fx) && std::isfinite(K.fy) && std::isfinite(K.cx) && std::isfinite(K.cy) &&
                        K.fx > 0.0 && K.fy > 0.0;
  if (K.width <= 0 || K.height <= 0 || !finite_k) return;
  BuildBounds(K, projection);

  const Eigen::Matrix3d R_WC = T_WC.linear();
  const Eigen::Vector3d p_WC = T_WC.translation();
  const Eigen::Matrix3d R_CW = R_WC.transpose();
  const double res = resolution_m_, range = max_range_m_;
  const double W = K.width, H = K.height;

  // the window-relative voxel box to scan: the frustum within range lies in
  // the pyramid from the camera to the image corners at optical depth max
  // range (a point within range has its depth within it), and in the range
  // sphere's box
  Eigen::Vector3d lo_m = p_WC - Eigen::Vector3d::Constant(range);
  Eigen::Vector3d hi_m = p_WC + Eigen::Vector3d::Constant(range);
  {
    Eigen::Vector3d plo = p_WC, phi = p_WC;
    for (int c = 0; c < 4; ++c) {
      const double U = (c & 1) ? W : 0.0, V = (c & 2) ? H : 0.0;
      const Eigen::Vector3d corner_C(range, -range * (U - K.cx) / K.fx, -range * (V - K.cy) / K.fy);
      const Eigen::Vector3d corner_W = p_WC + R_WC * corner_C;
      plo = plo.cwiseMin(corner_W);
      phi = phi.cwiseMax(corner_W);
    }
    lo_m = lo_m.cwiseMax(plo);
    hi_m = hi_m.cwiseMin(phi);
  }
  Eigen::Vector3i box_lo, box_hi;  // window-relative, inclusive; a voxel of margin for rounding
  for (int a = 0; a < 3; ++a) {
    box_lo[a] = std::max(0, FloorToInt(lo_m[a] / res - 0.5) - win.origin[a]);
    box_hi[a] = std::min(win.n - 1, FloorToInt(hi_m[a] / res - 0.5) + 1 - win.origin[a]);
    if (box_lo[a] > box_hi[a]) return;
  }

  // the camera-frame centre of window-relative voxel r is base + r.x ex + r.y ey + r.z ez
  const Eigen::Vector3d base =
      R_CW * ((win.origin.cast<double>().array() + 0.5).matrix() * res - p_WC);
  const Eigen::Vector3d ex = res * R_CW.col(0), ey = res * R_CW.col(1), ez = res * R_CW.col(2);
  const double inv_s = 1.0 / stride_;
  const double fxs = K.fx * inv_s, fys = K.fy * inv_s, cxs = K.cx * inv_s, cys = K.cy * inv_s;
  const auto cw = static_cast<unsigned>(cells_w_), ch = static_cast<unsigned>(cells_h_);
  const float* bound = bound_.data();
  const double dd = ex.squaredNorm(), r2 = range * range;
  size_t tested = 0;

  for (int rz = box_lo.z(); rz <= box_hi.z(); ++rz)
    for (int ry = box_lo.y(); ry <= box_hi.y(); ++ry) {
      // the row's x interval (real t = r.x): in front, the four frustum
      // planes (U >= 0, U <= W, V >= 0, V <= H with U = cx - fx y / x, V =
      // cy - fy z / x, multiplied by x > 0), the range sphere, the box
      const Eigen::Vector3d a = base + ry * ey + rz * ez;
      double t_lo = box_lo.x(), t_hi = box_hi.x();
      ClipLinear(a.x() - kMinDepth, ex.x(), &t_lo, &t_hi);
      ClipLinear(K.cx * a.x() - K.fx * a.y(), K.cx * ex.x() - K.fx * ex.y(), &t_lo, &t_hi);
      ClipLinear((W - K.cx) * a.x() + K.fx * a.y(), (W - K.cx) * ex.x() + K.fx * ex.y(), &t_lo, &t_hi);
      ClipLinear(K.cy * a.x() - K.fy * a.z(), K.cy * ex.x() - K.fy * ex.z(), &t_lo, &t_hi);
      ClipLinear((H - K.cy) * a.x() + K.fy * a.z(), (H - K.cy) * ex.x() + K.fy * ex.z(), &t_lo, &t_hi);
      if (!(t_lo <= t_hi)) continue;
      // |a + t ex|^2 <= range^2: dd t^2 + 2 (a . ex) t + |a|^2 - range^2 <= 0
      const double b = a.dot(ex), c = a.squaredNorm() - r2;
      const double disc = b * b - dd * c;
      if (!(disc >= 0.0)) continue;
      const double sq = std::sqrt(disc);
      t_lo = std::max(t_lo, (-b - sq) / dd);
      t_hi = std::min(t_hi, (-b + sq) / dd);
      if (!(t_lo <= t_hi)) continue;
      const int x_lo = std::max(box_lo.x(), static_cast<int>(std::ceil(t_lo)));
      const int x_hi = std::min(box_hi.x(), FloorToInt(t_hi));
      if (x_lo > x_hi) continue;
      tested += static_cast<size_t>(x_hi - x_lo + 1);

      // the row's voxels, one division each: flagged free before their block's bound
      uint8_t* row = rays->flags.data() + win.Relative(win.origin + Eigen::Vector3i(0, ry, rz));
      double x = a.x() + x_lo * ex.x(), y = a.y() + x_lo * ex.y(), z = a.z() + x_lo * ex.z();
      int first = win.n, last = -1;
      for (int rx = x_lo; rx <= x_hi; ++rx, x += ex.x(), y += ex.y(), z += ex.z()) {
        const double inv_x = 1.0 / x;
        const auto cu = static_cast<unsigned>(static_cast<int>(cxs - fxs * y * inv_x));
        const auto cv = static_cast<unsigned>(static_cast<int>(cys - fys * z * inv_x));
        if (cu >= cw || cv >= ch) continue;
        if (!(x < bound[cv * cw + cu])) continue;
        row[rx] |= kRayFree;
        first = std::min(first, rx);
        last = rx;
      }
      if (last < 0) continue;
      rays->lo = rays->lo.cwiseMin(Eigen::Vector3i(first, ry, rz));
      rays->hi = rays->hi.cwiseMax(Eigen::Vector3i(last, ry, rz));
    }
  last_tested_ = tested;
}

}  // namespace asaa::core
