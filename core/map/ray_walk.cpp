#include "core/map/ray_walk.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

#include "core/map/cpu_dispatch.hpp"


namespace asaa::core {

namespace {

// the direction below which an axis is degenerate (dir ~ 0)
constexpr double kDegenerate = 1e-12;

// true when point p (voxel units) lies in window win
bool InWindow(const VoxelWindow& win, const Eigen::Vector3d& p) {
  return (p.array() >= win.origin.cast<double>().array()).all() &&
         (p.array() < (win.origin.array() + win.n).cast<double>()).all();
}

// the part [*t0, *t1] of the segment s + t dir, t in [0, 1], inside window
// win; false when none is
bool ClipToWindow(const VoxelWindow& win, const Eigen::Vector3d& s, const Eigen::Vector3d& dir, bool end_inside,
                  double* t0, double* t1) {
  // none to do with s and the end voxel's centre inside it (every axis'
  // entry parameter is then <= 0 and its exit one >= 1, rounding included,
  // as the centre is half a voxel inside)
  const bool s_inside = InWindow(win, s);
  *t0 = 0.0;
  *t1 = 1.0;
  if (!(s_inside && end_inside)) {
    for (int a = 0; a < 3; ++a) {
      const double lo = win.origin[a], hi = win.origin[a] + win.n;
      if (std::abs(dir[a]) < kDegenerate) {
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

// fixed-point DDA constants (see DdaSetup)
constexpr int kFix = 48;
constexpr double kOne = static_cast<double>(int64_t{1} << kFix);
constexpr int64_t kDone = int64_t{1} << 62;  // beyond every real crossing (< 2^61), no overflow when advanced
constexpr int64_t kLate = int64_t{3} << 60;

// the walk's state from its crossings: per axis the first crossing and the
// one between crossings in fixed point (axes with a step and dir not ~0)
[[gnu::always_inline]] inline DdaState DdaFromCrossings(const VoxelWindow& win, const Eigen::Vector3i& c,
                                                        const Eigen::Vector3i& first, const bool degenerate[3],
                                                        const int64_t u_fix[3], const int64_t d_fix[3],
                                                        int64_t merge_fix) {
  DdaState w;
  w.steps = 0;
  for (int k = 0; k < 3; ++k) {
    const int step = first[k] > c[k] ? 1 : (first[k] < c[k] ? -1 : 0);
    const int rem = std::abs(first[k] - c[k]);
    w.steps += rem;
    w.inc[k] = step * (ptrdiff_t{1} << (k * win.log2));
    if (step == 0) {
      w.u[k] = w.l[k] = kDone;
      w.d[k] = 0;
    } else if (degenerate[k]) {
      w.u[k] = w.l[k] = kLate;
      w.d[k] = 0;
    } else {
      w.u[k] = u_fix[k];
      w.d[k] = d_fix[k];
      w.l[k] = w.u[k] + (rem - 1) * w.d[k];
    }
  }
  w.merge_fix = merge_fix;
  w.st = win.Relative(c);
  return w;
}

// the DDA walk from voxel c (already flagged) to voxel `first`, both in
// window win, along the line through e (the end voxel's centre) of
// direction dir (toward e); see CastRay for merge_tau. 3-D DDA
// (Amanatides-Woo) on the reversed line e - tau dir, stepping only along
// axes that still differ from `first` so it ends exactly there after
// |first - c|_1 steps. The crossing parameters are fixed point (2^-kFix) so
// the walk is integer adds and compares: an axis whose last crossing is past
// has its next crossing kDone, a degenerate one (dir ~ 0, left by clamping)
// kLate so it goes last; ties go to the highest axis, the mirror of a
// forward walk's order
DdaState DdaSetup(const VoxelWindow& win, const Eigen::Vector3i& c, const Eigen::Vector3i& first,
                  const Eigen::Vector3d& e, const Eigen::Vector3d& dir, double merge_tau) {
  bool degenerate[3];
  int64_t u_fix[3] = {0, 0, 0}, d_fix[3] = {0, 0, 0};
  for (int k = 0; k < 3; ++k) {
    degenerate[k] = std::abs(dir[k]) < kDegenerate;
    if (first[k] == c[k] || degenerate[k]) continue;
    // the reversed line moves by -dir; its next boundary toward `first`
    const double boundary = c[k] + (first[k] > c[k] ? 1.0 : 0.0);
    const double t = std::min(4.0, std::max(0.0, (e[k] - boundary) / dir[k]));
    u_fix[k] = static_cast<int64_t>(t * kOne);
    d_fix[k] = static_cast<int64_t>(std::min(4.0, 1.0 / std::abs(dir[k])) * kOne);
  }
  const int64_t merge_fix = merge_tau < 1.0 ? static_cast<int64_t>(merge_tau * kOne) : kDone;
  return DdaFromCrossings(win, c, first, degenerate, u_fix, d_fix, merge_fix);
}

// a walk's next step: the axis of the nearest crossing (ties to the highest)
// and the crossing it is at; the walk's state advanced
[[gnu::always_inline]] inline int64_t Step(DdaState* w) {
  const bool a0 = w->u[0] < std::min(w->u[1], w->u[2]);
  const bool a1 = !a0 && w->u[1] < w->u[2];
  const int k = a0 ? 0 : (a1 ? 1 : 2);
  const int64_t ta = w->u[k];
  w->st += w->inc[k];
  const int64_t n = ta + w->d[k];
  w->u[k] = n > w->l[k] ? kDone : n;
  --w->steps;
  return ta;
}

// the DDA walk of w, flagging each voxel free; with merge_tau < 1 it stops
// at the first voxel already freed this frame that it enters past line
// parameter merge_tau
void WalkDda(DdaState w, uint8_t* flags) {
  while (w.steps > 0) {
    const int64_t ta = Step(&w);
    const uint8_t f = flags[w.st];
    // merge: stop at a voxel already freed this frame once near the camera
    if ((f & kRayFree) && ta > w.merge_fix) break;
    flags[w.st] = f | kRayFree;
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

// the box of voxels flagged this frame grown over a segment's voxels c and first
void GrowBox(const VoxelWindow& win, const Eigen::Vector3i& c, const Eigen::Vector3i& first, RayFlags* rays) {
  const Eigen::Vector3i rc = c - win.origin, rf = first - win.origin;
  rays->lo = rays->lo.cwiseMin(rc.cwiseMin(rf));
  rays->hi = rays->hi.cwiseMax(rc.cwiseMax(rf));
}

// the segment of a ray from s (voxel units) to the centre of voxel `end`
// clipped to window win: its far voxel *c (the walk's start), its camera-side
// voxel *first, the end's centre *e and the direction *dir (s to e); the box
// of rays grown over them; false when none of it is in the window
bool RaySegment(const VoxelWindow& win, const Eigen::Vector3d& s, const Eigen::Vector3i& end, Eigen::Vector3i* c,
                Eigen::Vector3i* first, Eigen::Vector3d* e, Eigen::Vector3d* dir, RayFlags* rays) {
  *e = end.cast<double>().array() + 0.5;
  *dir = *e - s;
  const bool end_inside = win.ContainsIndex(end);
  // the segment clipped to the map box
  double t0 = 0.0, t1 = 1.0;
  if (!ClipToWindow(win, s, *dir, end_inside, &t0, &t1)) return false;
  *first = ClampFloor(win, s + t0 * *dir);                      // camera side
  *c = end_inside ? end : ClampFloor(win, s + t1 * *dir);       // far side, the walk's start
  GrowBox(win, *c, *first, rays);
  return true;
}

// the nearest crossing of w (the next step's)
[[gnu::always_inline]] inline int64_t NextCrossing(const DdaState& w) {
  return std::min(w.u[0], std::min(w.u[1], w.u[2]));
}

// the steps of walk w (ray k) before its merge point: each voxel's stamp
// lowered to k; w left at the first step past it
void WalkBeforeMerge(DdaState* w, uint16_t k, uint16_t* stamp) {
  while (w->steps > 0 && NextCrossing(*w) <= w->merge_fix) {
    Step(w);
    uint16_t& v = stamp[w->st];
    v = std::min(v, k);
  }
}

// ray k's walk added to the frame: its far voxel c flagged (a hit) or stamped
// (free) and the walk listed
[[gnu::always_inline]] inline void AddWalk(const VoxelWindow& win, size_t k, bool hit, const Eigen::Vector3i& c,
                                           const DdaState& w, RayFlags* rays, uint16_t* stamp, RayScratch* scratch) {
  const size_t sc = win.Relative(c);
  if (hit) {
    rays->flags[sc] |= kRayHit;
  } else {
    stamp[sc] = std::min(stamp[sc], static_cast<uint16_t>(k));
  }
  scratch->walks.push_back(w);
  scratch->index.push_back(static_cast<uint16_t>(k));
}

// ray k's segment and walk as RaySegment, DdaSetup and MergeTau give them
void SetupRay(const VoxelWindow& win, const Eigen::Vector3d& s, const RayEnd& r, size_t k, double merge_vox,
              RayFlags* rays, uint16_t* stamp, RayScratch* scratch) {
  Eigen::Vector3i c, first;
  Eigen::Vector3d e, dir;
  if (!RaySegment(win, s, r.end, &c, &first, &e, &dir, rays)) return;
  const DdaState w = DdaSetup(win, c, first, e, dir, MergeTau(s, r.end, merge_vox));
  AddWalk(win, k, r.hit && win.ContainsIndex(r.end), c, w, rays, stamp, scratch);
}

#if defined(ASAA_AVX2_TARGET)
// WalkBeforeMerge for walks[0, n), four at a time (each choice a mask, the
// same integer steps in the same order per walk; the stamps' min is
// commutative, so the order across walks does not matter); the last ones by
// WalkBeforeMerge
ASAA_AVX2_FN void WalkBeforeMergeAvx2(DdaState* walks, const uint16_t* index, size_t n,
                                                         uint16_t* stamp) {
  // lane state, kept in arrays between runs: a run lasts while every lane walks
  alignas(32) int64_t U[3][4], D[3][4], L[3][4], I[3][4], ST[4], STEPS[4], MF[4];
  size_t lane_walk[4];
  size_t next = 0;
  auto load = [&](int lane, size_t j) {
    const DdaState& w = walks[j];
    for (int a = 0; a < 3; ++a) {
      U[a][lane] = w.u[a];
      D[a][lane] = w.d[a];
      L[a][lane] = w.l[a];
      I[a][lane] = w.inc[a];
    }
    ST[lane] = static_cast<int64_t>(w.st);
    STEPS[lane] = w.steps;
    MF[lane] = w.merge_fix;
    lane_walk[lane] = j;
  };
  auto store = [&](int lane) {
    DdaState& w = walks[lane_walk[lane]];
    for (int a = 0; a < 3; ++a) w.u[a] = U[a][lane];
    w.st = static_cast<size_t>(ST[lane]);
    w.steps = static_cast<int>(STEPS[lane]);
  };
  // a lane is refilled with the next walk that has a step before its merge point
  auto refill = [&](int lane) {
    while (next < n) {
      const DdaState& w = walks[next];
      if (w.steps > 0 && NextCrossing(w) <= w.merge_fix) {
        load(lane, next++);
        return true;
      }
      ++next;
    }
    return false;
  };
  for (int lane = 0; lane < 4; ++lane)
    if (!refill(lane)) {
      // fewer than four walks: one at a time
      for (int k = 0; k < lane; ++k) {
        store(k);
        WalkBeforeMerge(&walks[lane_walk[k]], index[lane_walk[k]], stamp);
      }
      return;
    }
  const __m256i done = _mm256_set1_epi64x(kDone), one = _mm256_set1_epi64x(1);
  for (;;) {
    __m256i u0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(U[0]));
    __m256i u1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(U[1]));
    __m256i u2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(U[2]));
    const __m256i d0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(D[0]));
    const __m256i d1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(D[1]));
    const __m256i d2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(D[2]));
    const __m256i l0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(L[0]));
    const __m256i l1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(L[1]));
    const __m256i l2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(L[2]));
    const __m256i i0 = _mm256_load_si256(reinterpret_cast<const __m256i*>(I[0]));
    const __m256i i1 = _mm256_load_si256(reinterpret_cast<const __m256i*>(I[1]));
    const __m256i i2 = _mm256_load_si256(reinterpret_cast<const __m256i*>(I[2]));
    const __m256i mf = _mm256_load_si256(reinterpret_cast<const __m256i*>(MF));
    __m256i st = _mm256_load_si256(reinterpret_cast<const __m256i*>(ST));
    __m256i steps = _mm256_load_si256(reinterpret_cast<const __m256i*>(STEPS));
    const uint16_t k0 = index[lane_walk[0]], k1 = index[lane_walk[1]], k2 = index[lane_walk[2]],
                   k3 = index[lane_walk[3]];
    int ended;
    for (;;) {
      // the nearest crossing: axis 0 when below both others, else 1 when below 2, else 2
      const __m256i gt12 = _mm256_cmpgt_epi64(u1, u2);  // u2 < u1
      const __m256i min12 = _mm256_blendv_epi8(u1, u2, gt12);
      const __m256i a0 = _mm256_cmpgt_epi64(min12, u0);
      const __m256i ta = _mm256_blendv_epi8(min12, u0, a0);
      // a lane walks on while it has steps and its next crossing is before its merge point
      const __m256i stop = _mm256_or_si256(_mm256_cmpgt_epi64(ta, mf), _mm256_cmpgt_epi64(one, steps));
      ended = _mm256_movemask_pd(_mm256_castsi256_pd(stop));
      if (ended) break;
      const __m256i a1 = _mm256_andnot_si256(a0, _mm256_cmpgt_epi64(u2, u1));
      const __m256i a2 = _mm256_andnot_si256(_mm256_or_si256(a0, a1), _mm256_set1_epi64x(-1));
      st = _mm256_add_epi64(st, _mm256_or_si256(_mm256_or_si256(_mm256_and_si256(a0, i0), _mm256_and_si256(a1, i1)),
                                                _mm256_and_si256(a2, i2)));
      const __m256i n0 = _mm256_add_epi64(u0, d0), n1 = _mm256_add_epi64(u1, d1), n2 = _mm256_add_epi64(u2, d2);
      u0 = _mm256_blendv_epi8(u0, _mm256_blendv_epi8(n0, done, _mm256_cmpgt_epi64(n0, l0)), a0);
      u1 = _mm256_blendv_epi8(u1, _mm256_blendv_epi8(n1, done, _mm256_cmpgt_epi64(n1, l1)), a1);
      u2 = _mm256_blendv_epi8(u2, _mm256_blendv_epi8(n2, done, _mm256_cmpgt_epi64(n2, l2)), a2);
      steps = _mm256_sub_epi64(steps, one);
      // the four voxels' stamps lowered
      const __m128i lo = _mm256_castsi256_si128(st), hi = _mm256_extracti128_si256(st, 1);
      uint16_t* s0 = stamp + _mm_cvtsi128_si64(lo);
      uint16_t* s1 = stamp + _mm_extract_epi64(lo, 1);
      uint16_t* s2 = stamp + _mm_cvtsi128_si64(hi);
      uint16_t* s3 = stamp + _mm_extract_epi64(hi, 1);
      *s0 = std::min(*s0, k0);
      *s1 = std::min(*s1, k1);
      *s2 = std::min(*s2, k2);
      *s3 = std::min(*s3, k3);
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(U[0]), u0);
    _mm256_store_si256(reinterpret_cast<__m256i*>(U[1]), u1);
    _mm256_store_si256(reinterpret_cast<__m256i*>(U[2]), u2);
    _mm256_store_si256(reinterpret_cast<__m256i*>(ST), st);
    _mm256_store_si256(reinterpret_cast<__m256i*>(STEPS), steps);
    // the walks that reached their merge point (or their end) handed back,
    // their lanes refilled; once the walks run out, the rest one at a time
    bool out = false;
    for (int lane = 0; lane < 4; ++lane) {
      if (!((ended >> lane) & 1)) continue;
      store(lane);
      if (!refill(lane)) {
        out = true;
        lane_walk[lane] = n;  // empty
      }
    }
    if (out) {
      for (int lane = 0; lane < 4; ++lane) {
        if (lane_walk[lane] == n) continue;
        store(lane);
        WalkBeforeMerge(&walks[lane_walk[lane]], index[lane_walk[lane]], stamp);
      }
      return;
    }
  }
}

// x (whole, in [0, 2^52)) as an integer (AVX2 has no double to int64)
ASAA_AVX2_FN inline __m256i WholeToInt64(__m256d x) {
  const __m256d magic = _mm256_set1_pd(4503599627370496.0);  // 2^52
  return _mm256_sub_epi64(_mm256_castpd_si256(_mm256_add_pd(x, magic)), _mm256_castpd_si256(magic));
}

// (int64_t)(x) for x in [0, 2^52): truncated, then whole
ASAA_AVX2_FN inline __m256i TruncToInt64(__m256d x) {
  return WholeToInt64(_mm256_round_pd(x, _MM_FROUND_TO_ZERO | _MM_FROUND_NO_EXC));
}

// the 64-bit lane masks of four 32-bit lane masks, and back
ASAA_AVX2_FN inline __m256d WideMask(__m128i m32) { return _mm256_castsi256_pd(_mm256_cvtepi32_epi64(m32)); }
ASAA_AVX2_FN inline __m128i NarrowMask(__m256d m64) {
  return _mm256_castsi256_si128(
      _mm256_permutevar8x32_epi32(_mm256_castpd_si256(m64), _mm256_setr_epi32(0, 2, 4, 6, 1, 3, 5, 7)));
}

// ClampFloor of four points' coordinate p into [lo, hi]: FloorToInt's
// truncation, less one where it went up
ASAA_AVX2_FN inline __m128i ClampFloor4(__m256d p, __m128i lo, __m128i hi) {
  __m128i i = _mm256_cvttpd_epi32(p);
  i = _mm_add_epi32(i, NarrowMask(_mm256_cmp_pd(p, _mm256_cvtepi32_pd(i), _CMP_LT_OQ)));
  return _mm_min_epi32(_mm_max_epi32(i, lo), hi);
}

// SetupRay for ends[0, n - n % 4), four rays at a time: the same divisions,
// products, sums, square roots, compares and selects in the same order per
// ray (std::min(a, b) is b < a ? b : a, std::max(a, b) is a < b ? b : a); the
// rays with a segment added in order
ASAA_AVX2_FN void SetupRaysAvx2(const VoxelWindow& win, const Eigen::Vector3d& s, const std::vector<RayEnd>& ends,
                                double merge_vox, RayFlags* rays, uint16_t* stamp, RayScratch* scratch) {
  const bool s_inside = InWindow(win, s);
  __m256d vs[3], lo_s[3], hi_s[3];
  __m128i wo[3], whi[3];
  bool s_out[3];
  for (int a = 0; a < 3; ++a) {
    const double lo = win.origin[a], hi = win.origin[a] + win.n;
    vs[a] = _mm256_set1_pd(s[a]);
    lo_s[a] = _mm256_set1_pd(lo - s[a]);
    hi_s[a] = _mm256_set1_pd(hi - s[a]);
    s_out[a] = s[a] < lo || s[a] >= hi;
    wo[a] = _mm_set1_epi32(win.origin[a]);
    whi[a] = _mm_set1_epi32(win.origin[a] + win.n - 1);
  }
  const __m256d sign = _mm256_set1_pd(-0.0), deg = _mm256_set1_pd(kDegenerate), zero = _mm256_setzero_pd(),
                one = _mm256_set1_pd(1.0), four = _mm256_set1_pd(4.0), half = _mm256_set1_pd(0.5),
                fix = _mm256_set1_pd(kOne), vmerge = _mm256_set1_pd(merge_vox), tiny = _mm256_set1_pd(1e-9);
  const __m128i none = _mm_set1_epi32(-1), nn = _mm_set1_epi32(win.n);
  alignas(32) int32_t C[3][4], F[3][4], IN[4];
  // the box of the rays' voxels (window-relative), per lane
  __m128i box_lo[3], box_hi[3];
  for (int a = 0; a < 3; ++a) {
    box_lo[a] = _mm_set1_epi32(rays->lo[a]);
    box_hi[a] = _mm_set1_epi32(rays->hi[a]);
  }
  alignas(32) int64_t U[3][4], D[3][4], MF[4], DG[3][4], BAD[4];
  const size_t n4 = ends.size() - ends.size() % 4;
  for (size_t j = 0; j < n4; j += 4) {
    alignas(16) int32_t E[3][4];
    for (int lane = 0; lane < 4; ++lane)
      for (int a = 0; a < 3; ++a) E[a][lane] = ends[j + static_cast<size_t>(lane)].end[a];
    __m128i ei[3], inside = none;
    __m256d e[3], dir[3], absd[3], dg[3];
    for (int a = 0; a < 3; ++a) {
      ei[a] = _mm_load_si128(reinterpret_cast<const __m128i*>(E[a]));
      const __m128i r = _mm_sub_epi32(ei[a], wo[a]);
      inside = _mm_and_si128(inside, _mm_and_si128(_mm_cmpgt_epi32(r, none), _mm_cmpgt_epi32(nn, r)));
      e[a] = _mm256_add_pd(_mm256_cvtepi32_pd(ei[a]), half);
      dir[a] = _mm256_sub_pd(e[a], vs[a]);
      absd[a] = _mm256_andnot_pd(sign, dir[a]);
      dg[a] = _mm256_cmp_pd(absd[a], deg, _CMP_LT_OQ);
    }
    const __m256d in_pd = WideMask(inside);
    // ClipToWindow: the lanes with s or the end outside
    const __m256d clip = s_inside ? _mm256_andnot_pd(in_pd, _mm256_castsi256_pd(_mm256_set1_epi64x(-1)))
                                  : _mm256_castsi256_pd(_mm256_set1_epi64x(-1));
    __m256d t0 = zero, t1 = one, bad = zero;
    if (_mm256_movemask_pd(clip) != 0) {
      for (int a = 0; a < 3; ++a) {
        if (s_out[a]) bad = _mm256_or_pd(bad, _mm256_and_pd(clip, dg[a]));
        const __m256d ta = _mm256_div_pd(lo_s[a], dir[a]), tb = _mm256_div_pd(hi_s[a], dir[a]);
        const __m256d sw = _mm256_cmp_pd(ta, tb, _CMP_GT_OQ);
        const __m256d tlo = _mm256_blendv_pd(ta, tb, sw), thi = _mm256_blendv_pd(tb, ta, sw);
        const __m256d use = _mm256_andnot_pd(dg[a], clip);
        const __m256d t0n = _mm256_blendv_pd(t0, tlo, _mm256_cmp_pd(t0, tlo, _CMP_LT_OQ));
        const __m256d t1n = _mm256_blendv_pd(t1, thi, _mm256_cmp_pd(thi, t1, _CMP_LT_OQ));
        t0 = _mm256_blendv_pd(t0, t0n, use);
        t1 = _mm256_blendv_pd(t1, t1n, use);
      }
      bad = _mm256_or_pd(bad, _mm256_and_pd(clip, _mm256_cmp_pd(t0, t1, _CMP_GT_OQ)));
    }
    // MergeTau: the length of dir, x^2 + (y^2 + z^2) as Eigen's norm of its expression
    __m256d mfix = _mm256_castsi256_pd(_mm256_set1_epi64x(kDone));
    if (merge_vox > 0.0) {
      const __m256d sq = _mm256_add_pd(_mm256_mul_pd(dir[0], dir[0]),
                                       _mm256_add_pd(_mm256_mul_pd(dir[1], dir[1]), _mm256_mul_pd(dir[2], dir[2])));
      __m256d len = _mm256_sqrt_pd(sq);
      len = _mm256_blendv_pd(len, tiny, _mm256_cmp_pd(len, tiny, _CMP_LT_OQ));
      __m256d tau = _mm256_sub_pd(one, _mm256_div_pd(vmerge, len));
      tau = _mm256_blendv_pd(zero, tau, _mm256_cmp_pd(zero, tau, _CMP_LT_OQ));
      mfix = _mm256_blendv_pd(mfix, _mm256_castsi256_pd(TruncToInt64(_mm256_mul_pd(tau, fix))),
                              _mm256_cmp_pd(tau, one, _CMP_LT_OQ));
    }
    // the segment's voxels, then DdaSetup's crossings
    for (int a = 0; a < 3; ++a) {
      const __m128i first = ClampFloor4(_mm256_add_pd(vs[a], _mm256_mul_pd(t0, dir[a])), wo[a], whi[a]);
      const __m128i cfar = ClampFloor4(_mm256_add_pd(vs[a], _mm256_mul_pd(t1, dir[a])), wo[a], whi[a]);
      const __m128i c = _mm_blendv_epi8(cfar, ei[a], inside);
      _mm_store_si128(reinterpret_cast<__m128i*>(F[a]), first);
      _mm_store_si128(reinterpret_cast<__m128i*>(C[a]), c);
      const __m256d up = WideMask(_mm_cmpgt_epi32(first, c));
      const __m256d boundary = _mm256_add_pd(_mm256_cvtepi32_pd(c), _mm256_blendv_pd(zero, one, up));
      __m256d t = _mm256_div_pd(_mm256_sub_pd(e[a], boundary), dir[a]);
      t = _mm256_blendv_pd(zero, t, _mm256_cmp_pd(zero, t, _CMP_LT_OQ));
      t = _mm256_blendv_pd(four, t, _mm256_cmp_pd(t, four, _CMP_LT_OQ));
      __m256d inv = _mm256_div_pd(one, absd[a]);
      inv = _mm256_blendv_pd(four, inv, _mm256_cmp_pd(inv, four, _CMP_LT_OQ));
      _mm256_store_si256(reinterpret_cast<__m256i*>(U[a]), TruncToInt64(_mm256_mul_pd(t, fix)));
      _mm256_store_si256(reinterpret_cast<__m256i*>(D[a]), TruncToInt64(_mm256_mul_pd(inv, fix)));
      _mm256_store_si256(reinterpret_cast<__m256i*>(DG[a]), _mm256_castpd_si256(dg[a]));
    }
    _mm256_store_si256(reinterpret_cast<__m256i*>(MF), _mm256_castpd_si256(mfix));
    _mm256_store_si256(reinterpret_cast<__m256i*>(BAD), _mm256_castpd_si256(bad));
    _mm_store_si128(reinterpret_cast<__m128i*>(IN), inside);
    const __m128i good = _mm_xor_si128(NarrowMask(bad), none);
    for (int a = 0; a < 3; ++a) {
      const __m128i rc = _mm_sub_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(C[a])), wo[a]);
      const __m128i rf = _mm_sub_epi32(_mm_load_si128(reinterpret_cast<const __m128i*>(F[a])), wo[a]);
      box_lo[a] = _mm_blendv_epi8(box_lo[a], _mm_min_epi32(box_lo[a], _mm_min_epi32(rc, rf)), good);
      box_hi[a] = _mm_blendv_epi8(box_hi[a], _mm_max_epi32(box_hi[a], _mm_max_epi32(rc, rf)), good);
    }
    for (int lane = 0; lane < 4; ++lane) {
      if (BAD[lane] != 0) continue;
      const size_t k = j + static_cast<size_t>(lane);
      const Eigen::Vector3i c(C[0][lane], C[1][lane], C[2][lane]), first(F[0][lane], F[1][lane], F[2][lane]);
      const bool degenerate[3] = {DG[0][lane] != 0, DG[1][lane] != 0, DG[2][lane] != 0};
      const int64_t u_fix[3] = {U[0][lane], U[1][lane], U[2][lane]}, d_fix[3] = {D[0][lane], D[1][lane], D[2][lane]};
      const DdaState w = DdaFromCrossings(win, c, first, degenerate, u_fix, d_fix, MF[lane]);
      AddWalk(win, k, ends[k].hit && IN[lane] != 0, c, w, rays, stamp, scratch);
    }
  }
  for (int a = 0; a < 3; ++a) {
    alignas(16) int32_t lo[4], hi[4];
    _mm_store_si128(reinterpret_cast<__m128i*>(lo), box_lo[a]);
    _mm_store_si128(reinterpret_cast<__m128i*>(hi), box_hi[a]);
    rays->lo[a] = std::min(std::min(lo[0], lo[1]), std::min(lo[2], lo[3]));
    rays->hi[a] = std::max(std::max(hi[0], hi[1]), std::max(hi[2], hi[3]));
  }
}
#endif

}  // namespace

void SetupDdaWalks(const VoxelWindow& win, const Eigen::Vector3d& s, const std::vector<RayEnd>& ends,
                   double merge_vox, RayFlags* rays, RayScratch* scratch) {
  if (rays->stamp.size() != rays->flags.size()) rays->stamp.assign(rays->flags.size(), kNoStamp);
  uint16_t* stamp = rays->stamp.data();
  rays->stamped = true;
  scratch->walks.clear();
  scratch->index.clear();
  size_t k = 0;
#if defined(ASAA_AVX2_TARGET)
  if (CpuHasAvx2() && !scratch->scalar) {
    SetupRaysAvx2(win, s, ends, merge_vox, rays, stamp, scratch);
    k = ends.size() - ends.size() % 4;
  }
#endif
  for (; k < ends.size(); ++k) SetupRay(win, s, ends[k], k, merge_vox, rays, stamp, scratch);
}

void CastRaysDda(const VoxelWindow& win, const Eigen::Vector3d& s, const std::vector<RayEnd>& ends,
                 double merge_vox, RayFlags* rays, RayScratch* scratch) {
  if (ends.size() >= kNoStamp) {
    // too many for a 16-bit stamp: one ray at a time
    for (const RayEnd& r : ends) CastRay(win, RayWalk::kDda, s, r.end, r.hit, MergeTau(s, r.end, merge_vox), rays);
    return;
  }
  SetupDdaWalks(win, s, ends, merge_vox, rays, scratch);
  uint16_t* stamp = rays->stamp.data();
  std::vector<DdaState>& walks = scratch->walks;
  const std::vector<uint16_t>& index = scratch->index;
  // every walk up to its merge point, in any order
#if defined(ASAA_AVX2_TARGET)
  if (CpuHasAvx2() && !scratch->scalar) {
    WalkBeforeMergeAvx2(walks.data(), index.data(), walks.size(), stamp);
  } else
#endif
  {
    for (size_t j = 0; j < walks.size(); ++j) WalkBeforeMerge(&walks[j], index[j], stamp);
  }
  // then past it, in order: a ray stops at a voxel freed by a ray before it
  for (size_t j = 0; j < walks.size(); ++j) {
    DdaState w = walks[j];
    const uint16_t k = index[j];
    while (w.steps > 0) {
      Step(&w);
      uint16_t& v = stamp[w.st];
      if (v < k) break;
      v = k;
    }
  }
}

void CastRay(const VoxelWindow& win, RayWalk walk, const Eigen::Vector3d& s, const Eigen::Vector3i& end, bool hit,
             double merge_tau, RayFlags* rays) {
  Eigen::Vector3i c, first;
  Eigen::Vector3d e, dir;
  if (!RaySegment(win, s, end, &c, &first, &e, &dir, rays)) return;
  rays->flags[win.Relative(c)] |= (hit && win.ContainsIndex(end)) ? kRayHit : kRayFree;
  if (walk == RayWalk::kBresenham) {
    WalkBresenham(win, c, first, merge_tau, rays->flags.data());
  } else {
    WalkDda(DdaSetup(win, c, first, e, dir, merge_tau), rays->flags.data());
  }
}

}  // namespace asaa::core
