#include "core/map/row_keys.hpp"

#include <limits>

#include <Eigen/Core>


#include "core/map/cpu_dispatch.hpp"
#include "core/map/end_voxels.hpp"
#include "core/map/voxel_window.hpp"

namespace asaa::core {

namespace {

// the end voxel keys of pixels [u0, n) of a row into keys[u0, n)
// (kEndHitBit set for a hit, kNoEndKey without one) without the exclusion
// boxes: the point, clipped to max range, floored per axis (FloorToInt) and
// packed (PackEndKey)
void KeysScalar(const RowTerms& t, int u0, int n, uint64_t* keys) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  for (int u = u0; u < n; ++u) {
    const double dep_in = t.depth[u];
    const bool valid = dep_in > 0.0 && dep_in < kInf;
    const double dep = valid ? dep_in : 0.0;
    const double r2 = dep * dep * (t.q + t.col_a2[u]);
    const bool in_range = r2 <= t.max_r2;
    const double scale = in_range ? dep : t.far[u];
    const Eigen::Vector3i idx(FloorToInt((t.px + scale * (t.dx + t.col_x[u])) * t.inv_res),
                              FloorToInt((t.py + scale * (t.dy + t.col_y[u])) * t.inv_res),
                              FloorToInt((t.pz + scale * (t.dz + t.col_z[u])) * t.inv_res));
    const uint64_t key = PackEndKey(idx) | (valid && in_range ? kEndHitBit : 0);
    keys[u] = valid && !(r2 < t.min_r2) ? key : kNoEndKey;
  }
}

#if defined(ASAA_AVX2_TARGET)
// KeysScalar four pixels a step, each choice a mask: the same IEEE
// operations in the same order (no FMA), so the same keys bit for bit; the
// last n % 4 pixels by KeysScalar
ASAA_AVX2_FN void KeysAvx2(const RowTerms& t, int n, uint64_t* keys) {
  const __m256d zero = _mm256_setzero_pd(), inf = _mm256_set1_pd(std::numeric_limits<double>::infinity());
  const __m256d q = _mm256_set1_pd(t.q), min_r2 = _mm256_set1_pd(t.min_r2), max_r2 = _mm256_set1_pd(t.max_r2);
  const __m256d inv_res = _mm256_set1_pd(t.inv_res);
  const __m256d p[3] = {_mm256_set1_pd(t.px), _mm256_set1_pd(t.py), _mm256_set1_pd(t.pz)};
  const __m256d d[3] = {_mm256_set1_pd(t.dx), _mm256_set1_pd(t.dy), _mm256_set1_pd(t.dz)};
  const double* col[3] = {t.col_x, t.col_y, t.col_z};
  const __m256i off = _mm256_set1_epi64x(int64_t{1} << 20), m21 = _mm256_set1_epi64x((int64_t{1} << 21) - 1);
  const __m256i hit_bit = _mm256_set1_epi64x(static_cast<int64_t>(kEndHitBit));
  const __m256i none = _mm256_set1_epi64x(static_cast<int64_t>(kNoEndKey));
  int u = 0;
  for (; u + 4 <= n; u += 4) {
    const __m256d dep_in = _mm256_cvtps_pd(_mm_loadu_ps(t.depth + u));
    const __m256d valid =
        _mm256_and_pd(_mm256_cmp_pd(dep_in, zero, _CMP_GT_OQ), _mm256_cmp_pd(dep_in, inf, _CMP_LT_OQ));
    const __m256d dep = _mm256_and_pd(dep_in, valid);
    const __m256d r2 = _mm256_mul_pd(_mm256_mul_pd(dep, dep), _mm256_add_pd(q, _mm256_loadu_pd(t.col_a2 + u)));
    const __m256d in_range = _mm256_cmp_pd(r2, max_r2, _CMP_LE_OQ);
    const __m256d scale = _mm256_blendv_pd(_mm256_loadu_pd(t.far + u), dep, in_range);
    __m256i packed = _mm256_setzero_si256();
    for (int a = 0; a < 3; ++a) {
      const __m256d c = _mm256_loadu_pd(col[a] + u);
      const __m256d x = _mm256_mul_pd(_mm256_add_pd(p[a], _mm256_mul_pd(scale, _mm256_add_pd(d[a], c))), inv_res);
      // FloorToInt: truncate, less one where that rounded up
      const __m128i tr = _mm256_cvttpd_epi32(x);
      const __m256i up = _mm256_castpd_si256(_mm256_cmp_pd(x, _mm256_cvtepi32_pd(tr), _CMP_LT_OQ));
      const __m256i i = _mm256_add_epi64(_mm256_cvtepi32_epi64(tr), up);  // up is -1 where set
      const __m256i field = _mm256_and_si256(_mm256_add_epi64(i, off), m21);
      packed = _mm256_or_si256(packed, _mm256_sllv_epi64(field, _mm256_set1_epi64x(21 * a)));
    }
    const __m256i hit = _mm256_and_si256(_mm256_castpd_si256(_mm256_and_pd(valid, in_range)), hit_bit);
    const __m256d keep = _mm256_and_pd(valid, _mm256_cmp_pd(r2, min_r2, _CMP_NLT_UQ));
    const __m256i key = _mm256_blendv_epi8(none, _mm256_or_si256(packed, hit), _mm256_castpd_si256(keep));
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + u), key);
  }
  KeysScalar(t, u, n, keys);
}
#endif

// the hits of keys[u0, u1] whose point lies in the box [lo, hi] (m) given
// kNoEndKey (the point of KeysScalar at the hit's depth, the same arithmetic)
void BoxOutScalar(const RowTerms& t, const double* lo, const double* hi, int u0, int u1, uint64_t* keys) {
  for (int u = u0; u <= u1; ++u) {
    if (keys[u] == kNoEndKey || !(keys[u] & kEndHitBit)) continue;
    const double dep = t.depth[u];
    const double x = t.px + dep * (t.dx + t.col_x[u]);
    const double y = t.py + dep * (t.dy + t.col_y[u]);
    const double z = t.pz + dep * (t.dz + t.col_z[u]);
    if (lo[0] <= x && lo[1] <= y && lo[2] <= z && x <= hi[0] && y <= hi[1] && z <= hi[2]) keys[u] = kNoEndKey;
  }
}

#if defined(ASAA_AVX2_TARGET)
// BoxOutScalar four pixels a step, each choice a mask (the same arithmetic)
ASAA_AVX2_FN void BoxOutAvx2(const RowTerms& t, const double* lo, const double* hi, int u0,
                                                int u1, uint64_t* keys) {
  const __m256d p[3] = {_mm256_set1_pd(t.px), _mm256_set1_pd(t.py), _mm256_set1_pd(t.pz)};
  const __m256d d[3] = {_mm256_set1_pd(t.dx), _mm256_set1_pd(t.dy), _mm256_set1_pd(t.dz)};
  const double* col[3] = {t.col_x, t.col_y, t.col_z};
  const __m256i none = _mm256_set1_epi64x(static_cast<int64_t>(kNoEndKey)), zero = _mm256_setzero_si256();
  int u = u0;
  for (; u + 3 <= u1; u += 4) {
    const __m256i k = _mm256_loadu_si256(reinterpret_cast<const __m256i*>(keys + u));
    // a hit: the hit bit (the sign) set, and not kNoEndKey
    __m256d in = _mm256_castsi256_pd(_mm256_andnot_si256(_mm256_cmpeq_epi64(k, none), _mm256_cmpgt_epi64(zero, k)));
    if (_mm256_movemask_pd(in) == 0) continue;
    const __m256d dep = _mm256_cvtps_pd(_mm_loadu_ps(t.depth + u));
    for (int a = 0; a < 3; ++a) {
      const __m256d x = _mm256_add_pd(p[a], _mm256_mul_pd(dep, _mm256_add_pd(d[a], _mm256_loadu_pd(col[a] + u))));
      in = _mm256_and_pd(in, _mm256_and_pd(_mm256_cmp_pd(_mm256_set1_pd(lo[a]), x, _CMP_LE_OQ),
                                           _mm256_cmp_pd(x, _mm256_set1_pd(hi[a]), _CMP_LE_OQ)));
    }
    _mm256_storeu_si256(reinterpret_cast<__m256i*>(keys + u), _mm256_blendv_epi8(k, none, _mm256_castpd_si256(in)));
  }
  BoxOutScalar(t, lo, hi, u, u1, keys);
}
#endif

}  // namespace

void RowKeys(const RowTerms& t, int n, uint64_t* keys, RowKernel kernel) {
  (void)kernel;  // (no choice without AVX2 code)
#if defined(ASAA_AVX2_TARGET)
  if (kernel == RowKernel::kBest && CpuHasAvx2()) {
    KeysAvx2(t, n, keys);
    return;
  }
#endif
  KeysScalar(t, 0, n, keys);
}

void BoxOutHits(const RowTerms& t, const double* lo, const double* hi, int u0, int u1, uint64_t* keys,
                RowKernel kernel) {
  (void)kernel;
#if defined(ASAA_AVX2_TARGET)
  if (kernel == RowKernel::kBest && CpuHasAvx2()) {
    BoxOutAvx2(t, lo, hi, u0, u1, keys);
    return;
  }
#endif
  BoxOutScalar(t, lo, hi, u0, u1, keys);
}

}  // namespace asaa::core
