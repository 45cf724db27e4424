#include "core/map/ray_walk.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace asaa::core {

namespace {

// the part [*t0, *t1] of the segment s + t dir, t in [0, 1], inside window
// win; false when none is
bool ClipToWindow(const VoxelWindow& win, const Eigen::Vector3d& s, const Eigen::Vector3d& dir, bool end_inside,
                  double* t0, double* t1) {
  // none to do with s and the end voxel's centre inside it (every axis'
  // entry parameter is then <= 0 and its exit one >= 1, rounding included,
  // as the centre is half a voxel inside)
  const bool s_inside = (s.array() >= win.origin.cast<double>().array()).all() &&
                        (s.array() < (win.origin.array() + win.n).cast<double>()).all();
  *t0 = 0.0;
  *t1 = 1.0;
  if (!(s_inside && end_inside)) {
    for (int a = 0; a < 3; ++a) {
      const double lo = win.origin[a], hi = win.origin[a] + win.n;
      if (std::abs(dir[a]) < 1e-12) {
        if (s[a] < lo || s[a] >= hi) return false;
        continue;
      }
      double ta = (lo - s[a]) / dir[a], tb = (hi - s[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      *t0 = std::max(*t0, ta);
      *t1 = std::min(*t1, tb);
    }
    if (*t0 > *t1) return false;
  }
  return true;
}

// the voxel of p (voxel units), clamped into window win (twice per ray: inlined)
[[gnu::always_inline]] inline Eigen::Vector3i ClampFloor(const VoxelWindow& win, const Eigen::Vector3d& p) {
  const Eigen::Vector3i lo_i = win.origin;
  const Eigen::Vector3i hi_i = win.origin + Eigen::Vector3i::Constant(win.n - 1);
  Eigen::Vector3i i(FloorToInt(p.x()), FloorToInt(p.y()), FloorToInt(p.z()));
  return Eigen::Vector3i(i.cwiseMax(lo_i).cwiseMin(hi_i));
}

// the DDA walk from voxel c (already flagged) to voxel `first`, both in window
// win, along the line through e (the end voxel's centre) of direction dir
// (toward e); see CastRay for merge_tau
void WalkDda(const VoxelWindow& win, const Eigen::Vector3i& c, const Eigen::Vector3i& first,
             const Eigen::Vector3d& e, const Eigen::Vector3d& dir, double merge_tau, uint8_t* flags) {
  // 3-D DDA (Amanatides-Woo) on the reversed line e - tau dir, stepping only
  // along axes that still differ from `first` so it ends exactly there after
  // |first - c|_1 steps. The crossing parameters are fixed point (2^-kFix) so
  // the walk is integer adds and compares (branches, which predict well:
  // a ray's steps follow a near-periodic pattern of axes): an axis
  // whose last crossing is past has tau_next = kDone, a degenerate one (dir ~
  // 0, left by clamping) kLate so it goes last; ties go to the highest axis,
  // the mirror of a forward walk's order
  constexpr int kFix = 48;
  constexpr double kOne = static_cast<double>(int64_t{1} << kFix);
  constexpr int64_t kDone = int64_t{1} << 62;  // beyond every real crossing (< 2^61), no overflow when advanced
  constexpr int64_t kLate = int64_t{3} << 60;
  ptrdiff_t inc[3];        // window-relative index increment of one step along each axis
  int64_t tau[3];          // next crossing
  int64_t dtau[3];         // between crossings
  int64_t tau_last[3];     // last crossing
  int steps = 0;
  for (int k = 0; k < 3; ++k) {
    const int step = first[k] > c[k] ? 1 : (first[k] < c[k] ? -1 : 0);
    const int rem = std::abs(first[k] - c[k]);
    steps += rem;
    inc[k] = step * (ptrdiff_t{1} << (k * win.log2));
    if (step == 0) {
      tau[k] = tau_last[k] = kDone;
      dtau[k] = 0;
    } else if (std::abs(dir[k]) < 1e-12) {
      tau[k] = tau_last[k] = kLate;
      dtau[k] = 0;
    } else {
      // the reversed line moves by -dir; its next boundary toward `first`
      const double boundary = c[k] + (step > 0 ? 1.0 : 0.0);
      const double t = std::min(4.0, std::max(0.0, (e[k] - boundary) / dir[k]));
      tau[k] = static_cast<int64_t>(t * kOne);
      dtau[k] = static_cast<int64_t>(std::min(4.0, 1.0 / std::abs(dir[k])) * kOne);
      tau_last[k] = tau[k] + (rem - 1) * dtau[k];
    }
  }
  const int64_t merge_fix = merge_tau < 1.0 ? static_cast<int64_t>(merge_tau * kOne) : kDone;
  size_t st = win.Relative(c);
  const int64_t d0 = dtau[0], d1 = dtau[1], d2 = dtau[2];
  const int64_t l0 = tau_last[0], l1 = tau_last[1], l2 = tau_last[2];
  int64_t u0 = tau[0], u1 = tau[1], u2 = tau[2];
  const ptrdiff_t i0 = inc[0], i1 = inc[1], i2 = inc[2];
  for (; steps > 0; --steps) {
    // axis of the nearest crossing, then its next crossing (or done after its
    // last); selects, not branches: the axis pattern defeats the predictor
    const bool a0 = u0 < std::min(u1, u2);
    const bool a1 = !a0 && u1 < u2;
    const bool a2 = !a0 && !a1;
    const int64_t ta = a0 ? u0 : (a1 ? u1 : u2);
    st += a0 ? i0 : (a1 ? i1 : i2);
    const int64_t n0 = u0 + d0, n1 = u1 + d1, n2 = u2 + d2;
    u0 = a0 ? (n0 > l0 ? kDone : n0) : u0;
    u1 = a1 ? (n1 > l1 ? kDone : n1) : u1;
    u2 = a2 ? (n2 > l2 ? kDone : n2) : u2;
    const uint8_t f = flags[st];
    // merge: stop at a voxel already freed this frame once near the camera
    if ((f & kRayFree) && ta > merge_fix) break;
    flags[st] = f | kRayFree;
  }
}

// 3-D Bresenham from voxel `far` (already flagged) to voxel `near`, both in
// the map, as the authors' ewok insertFreeBresenham3D: one voxel per step
// along the axis of the largest difference, the others following their error
// terms, ending exactly at `near`; each voxel flagged free. With merge_tau < 1
// the walk stops at the first voxel already freed this frame past step
// merge_tau x steps (the line parameter, 1 at the camera); out of line, as
// the DDA walk's loop keeps its registers without it
[[gnu::noinline]] void WalkBresenham(const VoxelWindow& win, const Eigen::Vector3i& far, const Eigen::Vector3i& near, double merge_tau,
                   uint8_t* flags) {
  const Eigen::Vector3i d = near - far;
  const Eigen::Vector3i len = d.cwiseAbs();
  int major = 0;  // ties go to the lowest axis, as ewok's (l >= m && l >= n) chain
  if (len[1] > len[major]) major = 1;
  if (len[2] > len[major]) major = 2;
  const int a = (major + 1) % 3, b = (major + 2) % 3;
  auto inc = [&](int k) -> ptrdiff_t {
    return (d[k] < 0 ? -1 : 1) * (ptrdiff_t{1} << (k * win.log2));
  };
  const int l = len[major];
  const ptrdiff_t inc_m = inc(major), inc_a = inc(a), inc_b = inc(b);
  const int l2 = 2 * l, a2 = 2 * len[a], b2 = 2 * len[b];
  int err_a = a2 - l, err_b = b2 - l;
  const int merge_step = merge_tau < 1.0 ? static_cast<int>(merge_tau * l) : l;
  size_t st = win.Relative(far);
  for (int i = 1; i <= l; ++i) {
    // ewok's order: the minor axes move (on a positive error), then the major one
    const bool move_a = err_a > 0, move_b = err_b > 0;
    st += inc_m + (move_a ? inc_a : 0) + (move_b ? inc_b : 0);
    err_a += a2 - (move_a ? l2 : 0);
    err_b += b2 - (move_b ? l2 : 0);
    const uint8_t f = flags[st];
    if ((f & kRayFree) && i > merge_step) break;
    flags[st] = f | kRayFree;
  }
}

}  // namespace

void CastRay(const VoxelWindow& win, RayWalk walk, const Eigen::Vector3d& s, const Eigen::Vector3i& end, bool hit,
             double merge_tau, RayFlags* rays) {
  const Eigen::Vector3d e = end.cast<double>().array() + 0.5;
  const Eigen::Vector3d dir = e - s;
  const bool end_inside = win.ContainsIndex(end);
  // the segment clipped to the map box
  double t0 = 0.0, t1 = 1.0;
  if (!ClipToWindow(win, s, dir, end_inside, &t0, &t1)) return;
  const Eigen::Vector3i first = ClampFloor(win, s + t0 * dir);  // camera side
  const Eigen::Vector3i c = end_inside ? end : ClampFloor(win, s + t1 * dir);  // far side, the walk's start
  // the box of voxels flagged this frame
  const Eigen::Vector3i rc = c - win.origin, rf = first - win.origin;
  rays->lo = rays->lo.cwiseMin(rc.cwiseMin(rf));
  rays->hi = rays->hi.cwiseMax(rc.cwiseMax(rf));
  rays->flags[win.Relative(c)] |= (end_inside && hit) ? kRayHit : kRayFree;
  if (walk == RayWalk::kBresenham) {
    WalkBresenham(win, c, first, merge_tau, rays->flags.data());
  } else {
    WalkDda(win, c, first, e, dir, merge_tau, rays->flags.data());
  }
}

}  // namespace asaa::core
