#include "core/map/backprojection.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "core/map/end_voxels.hpp"
#include "core/map/row_keys.hpp"
#include "core/map/voxel_window.hpp"

namespace asaa::core {

BackProjection::BackProjection(double min_range_m, double max_range_m, double resolution_m, int pixel_stride)
    : max_range_m_(max_range_m),
      stride_(pixel_stride),
      inv_res_(1.0 / resolution_m),
      min_r2_(min_range_m * min_range_m),
      max_r2_(max_range_m * max_range_m) {}

void BackProjection::BeginFrame(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                                const std::vector<Eigen::AlignedBox3d>& exclusion_W) {
  depth_ = &depth;
  R_WC_ = T_WC.linear();
  p_WC_ = T_WC.translation();
  row_keys_.resize(static_cast<size_t>(depth.K.width));
  PrepareColumns(depth.K, R_WC_);
  PruneBoxes(depth.K, T_WC, exclusion_W);
}

// the per-column and per-pixel tables of back-projection for intrinsics K
// and camera rotation R_WC
void BackProjection::PrepareColumns(const CameraIntrinsics& K, const Eigen::Matrix3d& R_WC) {
  const int w_px = K.width, h_px = K.height;
  // a pixel centre (u + 0.5, v + 0.5) at depth x has p_C = x (1, a_u, b_v)
  // (CameraIntrinsics::BackProject), so p_W = p_WC + x (R_WC.col(0) +
  // b_v R_WC.col(2) + a_u R_WC.col(1)) and |p_C|^2 = x^2 (1 + b_v^2 + a_u^2):
  // the a_u terms per column, the b_v terms per row
  col_x_.resize(static_cast<size_t>(w_px));
  col_y_.resize(static_cast<size_t>(w_px));
  col_z_.resize(static_cast<size_t>(w_px));
  col_a2_.resize(static_cast<size_t>(w_px));
  for (int u = 0; u < w_px; ++u) {
    const double a = -(u + 0.5 - K.cx) / K.fx;
    col_x_[u] = a * R_WC(0, 1);
    col_y_[u] = a * R_WC(1, 1);
    col_z_[u] = a * R_WC(2, 1);
    col_a2_[u] = a * a;
  }
  // per pixel, the depth that puts its point at max range: max_range /
  // sqrt(1 + b_v^2 + a_u^2), which depends on the intrinsics only (kept
  // between frames with the intrinsics it was made for)
  const bool same_k = far_scale_.size() == static_cast<size_t>(w_px) * h_px && far_k_.width == K.width &&
                      far_k_.height == K.height && far_k_.fx == K.fx && far_k_.fy == K.fy && far_k_.cx == K.cx &&
                      far_k_.cy == K.cy;
  if (!same_k) {
    far_k_ = K;
    far_scale_.resize(static_cast<size_t>(w_px) * h_px);
    for (int v = 0; v < h_px; ++v) {
      const double b = -(v + 0.5 - K.cy) / K.fy;
      const double row_q = 1.0 + b * b;
      for (int u = 0; u < w_px; ++u)
        far_scale_[static_cast<size_t>(v) * w_px + u] = max_range_m_ / std::sqrt(row_q + col_a2_[u]);
    }
  }
}

// rects_: the exclusion boxes a hit point can lie in, with their pixel rectangles
void BackProjection::PruneBoxes(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC,
                                const std::vector<Eigen::AlignedBox3d>& exclusion_W) {
  const Eigen::Matrix3d R_WC = T_WC.linear();
  const Eigen::Vector3d p_WC = T_WC.translation();
  const int w_px = K.width, h_px = K.height;
  // exclusion boxes pruned per frame to those a hit point can lie in, each
  // with a conservative pixel rectangle (inclusive) holding every pixel whose
  // point can: a hit point is within max range of the camera, in front of it
  // (x_C = depth > 0), and a box wholly in front (x_C >= kFront at every
  // corner) projects into the hull of its corners' projections (u + 0.5 = cx
  // - fx y_C / x_C, likewise v), widened by a pixel for rounding (the point's
  // error, ~1e-14 m, moves it under 1e-8 px); a box reaching behind that
  // plane keeps the whole image. A pixel tests only the boxes whose
  // rectangle holds it, which drops exactly the points testing all would
  rects_.clear();
  {
    constexpr double kFront = 1e-3;  // (m)
    const double reach2 = (max_range_m_ + 1e-6) * (max_range_m_ + 1e-6);
    const bool finite_k = std::isfinite(K.fx) && std::isfinite(K.fy) && std::isfinite(K.cx) &&
                          std::isfinite(K.cy) && K.fx != 0.0 && K.fy != 0.0;
    for (const auto& box : exclusion_W) {
      // empty (or NaN) boxes contain nothing
      if (!(box.min().array() <= box.max().array()).all()) continue;
      // squared distance from the camera to the box
      double d2 = 0.0;
      for (int a = 0; a < 3; ++a) {
        const double g = std::max({0.0, box.min()[a] - p_WC[a], p_WC[a] - box.max()[a]});
        d2 += g * g;
      }
      if (d2 > reach2) continue;
      BoxRect r{&box, 0, w_px - 1, 0, h_px - 1, std::numeric_limits<double>::infinity(),
                -std::numeric_limits<double>::infinity()};
      double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
      bool front = finite_k;
      bool behind = true;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? box.max().x() : box.min().x(), c & 2 ? box.max().y() : box.min().y(),
                                     c & 4 ? box.max().z() : box.min().z());
        const Eigen::Vector3d p_C = R_WC.transpose() * (corner - p_WC);
        behind = behind && p_C.x() < -1e-6;
        r.x_lo = std::min(r.x_lo, p_C.x());
        r.x_hi = std::max(r.x_hi, p_C.x());
        if (!(p_C.x() >= kFront && p_C.allFinite())) {
          front = false;
          continue;
        }
        const double uc = K.cx - K.fx * p_C.y() / p_C.x(), vc = K.cy - K.fy * p_C.z() / p_C.x();
        u_lo = std::min(u_lo, uc);
        u_hi = std::max(u_hi, uc);
        v_lo = std::min(v_lo, vc);
        v_hi = std::max(v_hi, vc);
      }
      if (behind) continue;  // every point of it has x_C < 0
      if (front) {
        // pixel u has u + 0.5 in [u_lo, u_hi], widened by a pixel
        auto clip = [](double x, int lo, int hi) {
          return static_cast<int>(std::min(static_cast<double>(hi), std::max(static_cast<double>(lo), x)));
        };
        r.u0 = clip(std::floor(u_lo - 0.5) - 1.0, -1, w_px);
        r.u1 = clip(std::ceil(u_hi - 0.5) + 1.0, -1, w_px);
        r.v0 = clip(std::floor(v_lo - 0.5) - 1.0, -1, h_px);
        r.v1 = clip(std::ceil(v_hi - 0.5) + 1.0, -1, h_px);
        r.u0 = std::max(r.u0, 0);
        r.v0 = std::max(r.v0, 0);
        r.u1 = std::min(r.u1, w_px - 1);
        r.v1 = std::min(r.v1, h_px - 1);
        if (r.u0 > r.u1 || r.v0 > r.v1) continue;
      }
      rects_.push_back(r);
    }
  }
}

// one row's terms for the keys of its pixels, held by value in the row loops
// (their fields then stay in registers)
struct BackProjection::RowKeyer {
  const float* depth;                        // (width) the row's depths (m)
  const double *col_x, *col_y, *col_z;       // (width) see col_x_
  const double* col_a2;                      // (width) see col_a2_
  const double* far;                         // (width) the row's far_scale_
  Eigen::Vector3d p_WC;                      // camera position (m)
  Eigen::Vector3d dir;                       // R_WC.col(0) + b_v R_WC.col(2)
  double q;                                  // 1 + b_v^2
  double inv_res, min_r2, max_r2;            // see BackProjection
  const BoxRect* const* rects;               // the rectangles holding the row
  const BoxRect* const* rects_end;

  // the point of pixel u at depth (or far scale) scale, in the world (m)
  [[nodiscard]] Eigen::Vector3d Point(int u, double scale) const {
    return {p_WC.x() + scale * (dir.x() + col_x[u]), p_WC.y() + scale * (dir.y() + col_y[u]),
            p_WC.z() + scale * (dir.z() + col_z[u])};
  }
  // the keys of every pixel of the row into keys[0, width) (kEndHitBit set
  // for a hit, kNoEndKey without one)
  void AllKeys(int width, uint64_t* keys) const;
};

// the keys of every pixel of the row into keys[0, width): RowKeys, then
// each box's hits dropped over its rectangle's columns
void BackProjection::RowKeyer::AllKeys(int width, uint64_t* keys) const {
  const RowTerms t{depth,    col_x,    col_y,    col_z,    col_a2, far,     p_WC.x(), p_WC.y(),
                   p_WC.z(), dir.x(),  dir.y(),  dir.z(),  q,      inv_res, min_r2,   max_r2};
  RowKeys(t, width, keys);
  for (const BoxRect* const* r = rects; r != rects_end; ++r)
    BoxOutHits(t, (*r)->box->min().data(), (*r)->box->max().data(), (*r)->u0, (*r)->u1, keys);
}

// the terms of row v: its direction, far scales and exclusion rectangles
BackProjection::RowKeyer BackProjection::Row(int v) {
  const CameraIntrinsics& K = depth_->K;
  const int w_px = K.width;
  const double b = -(v + 0.5 - K.cy) / K.fy;
  RowKeyer k;
  k.depth = depth_->depth_m.data() + static_cast<size_t>(v) * w_px;
  k.col_x = col_x_.data();
  k.col_y = col_y_.data();
  k.col_z = col_z_.data();
  k.col_a2 = col_a2_.data();
  k.far = far_scale_.data() + static_cast<size_t>(v) * w_px;
  k.p_WC = p_WC_;
  k.dir = R_WC_.col(0) + b * R_WC_.col(2);
  k.q = 1.0 + b * b;
  k.inv_res = inv_res_;
  k.min_r2 = min_r2_;
  k.max_r2 = max_r2_;
  row_rects_.clear();
  for (const BoxRect& r : rects_)
    if (v >= r.v0 && v <= r.v1) row_rects_.push_back(&r);
  k.rects = row_rects_.data();
  k.rects_end = row_rects_.data() + row_rects_.size();
  return k;
}

// every pixel's key computed (vector arithmetic costs less than choosing the
// pixels), then the rule kept: a grid column's own, a column between two
// grid columns with equal keys theirs, any other its own
void BackProjection::GridRowKeys(int v, uint64_t* keys) {
  const int w_px = depth_->K.width;
  const int stride = stride_;
  Row(v).AllKeys(w_px, keys);
  for (int a = 0; a < w_px - 1; a += stride) {
    const int b = std::min(a + stride, w_px - 1);
    const uint64_t ka = keys[a];
    const bool same = ka == keys[b];
    for (int u = a + 1; u < b; ++u) keys[u] = same ? ka : keys[u];  // a select: a poor guess of the next one
  }
}

int BackProjection::BetweenRowKeys(int v, const uint64_t* lo, const uint64_t* hi, uint64_t* mid) {
  const int w_px = depth_->K.width;
  uint64_t* all = row_keys_.data();
  Row(v).AllKeys(w_px, all);
  int n = 0;
  for (int u = 0; u < w_px; ++u) {
    mid[n] = all[u];
    n += lo[u] != hi[u];
  }
  return n;
}

// the row's free depths without branches on the depth (noise and dropouts
// make them unpredictable; two pixels a step with SSE2), then the hits inside an exclusion box zeroed
// (the points of Key: the same tests in the same arithmetic)
void BackProjection::RowFreeDepths(int v, double hit_margin_m, float* free_depth_m) {
  const int w_px = depth_->K.width;
  const RowKeyer row = Row(v);
  const double inf = std::numeric_limits<double>::infinity();
  const float* depth = row.depth;
  const double* col_a2 = row.col_a2;
  const double* far = row.far;
  const double q = row.q, min_r2 = row.min_r2, max_r2 = row.max_r2;
  {
    int u = 0;
#if defined(__SSE2__)
    // two pixels a step, each choice a mask (the scalar loop's arithmetic)
    const __m128d zero = _mm_setzero_pd(), v_inf = _mm_set1_pd(inf), v_q = _mm_set1_pd(q);
    const __m128d v_min_r2 = _mm_set1_pd(min_r2), v_max_r2 = _mm_set1_pd(max_r2);
    const __m128d v_margin = _mm_set1_pd(hit_margin_m);
    for (; u + 2 <= w_px; u += 2) {
      const __m128 d_ps = _mm_castsi128_ps(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(depth + u)));
      const __m128d d_in = _mm_cvtps_pd(d_ps);
      const __m128d valid = _mm_and_pd(_mm_cmpgt_pd(d_in, zero), _mm_cmplt_pd(d_in, v_inf));
      const __m128d d = _mm_and_pd(d_in, valid);
      const __m128d r2 = _mm_mul_pd(_mm_mul_pd(d, d), _mm_add_pd(v_q, _mm_loadu_pd(col_a2 + u)));
      const __m128d hit = _mm_max_pd(_mm_sub_pd(d, v_margin), zero);
      const __m128d in_range = _mm_cmple_pd(r2, v_max_r2);
      const __m128d f = _mm_or_pd(_mm_and_pd(in_range, hit), _mm_andnot_pd(in_range, _mm_loadu_pd(far + u)));
      const __m128d keep = _mm_and_pd(valid, _mm_cmpge_pd(r2, v_min_r2));
      _mm_storel_pi(reinterpret_cast<__m64*>(free_depth_m + u), _mm_cvtpd_ps(_mm_and_pd(f, keep)));
    }
#endif
    for (; u < w_px; ++u) {
      const double dep_in = depth[u];
      const bool valid = dep_in > 0.0 && dep_in < inf;
      const double dep = valid ? dep_in : 0.0;
      const double r2 = dep * dep * (q + col_a2[u]);
      const double before = dep - hit_margin_m;
      const double f = r2 <= max_r2 ? (before > 0.0 ? before : 0.0) : far[u];
      free_depth_m[u] = valid && r2 >= min_r2 ? static_cast<float>(f) : 0.f;
    }
  }
  // a hit inside an exclusion box has no ray: each box's rectangle alone,
  // the point tested only at a depth within the box's (its corners' x_C
  // bound it, widened by 1 mm for the point's rounding)
  for (const BoxRect* const* r = row.rects; r != row.rects_end; ++r) {
    const Eigen::AlignedBox3d& box = *(*r)->box;
    const double x_lo = (*r)->x_lo - 1e-3, x_hi = (*r)->x_hi + 1e-3;
    for (int u = (*r)->u0; u <= (*r)->u1; ++u) {
      const double dep = depth[u];
      if (!(dep >= x_lo && dep <= x_hi) || free_depth_m[u] == 0.f) continue;
      if (!(dep * dep * (q + col_a2[u]) <= max_r2)) continue;
      if (box.contains(row.Point(u, dep))) free_depth_m[u] = 0.f;
    }
  }
}

}  // namespace asaa::core
