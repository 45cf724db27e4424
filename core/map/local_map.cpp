#include "core/map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <stdexcept>
#include <string>

#include "core/map/cpu_dispatch.hpp"

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

namespace asaa::core {

namespace {

// internal invariant: abort with file:line
#define ASAA_MAP_DEMAND(cond)                                                         \
  do {                                                                                \
    if (!(cond)) {                                                                    \
      std::fprintf(stderr, "%s:%d: invariant failed: %s\n", __FILE__, __LINE__, #cond); \
      std::abort();                                                                   \
    }                                                                                 \
  } while (0)

// params, or std::invalid_argument naming the first inconsistent one
const MapParams& Checked(const MapParams& params) {
  if (params.size_log2 < 2 || params.size_log2 > 9)
    throw std::invalid_argument("map.size_log2: expected an integer in [2, 9], got " +
                                std::to_string(params.size_log2));
  if (!(params.resolution_m > 0.0))
    throw std::invalid_argument("map.resolution_m: expected a number > 0");
  if (!(params.truncation_m > 0.0))
    throw std::invalid_argument("map.truncation_m: expected a number > 0");
  if (!(params.max_range_m > params.min_range_m))
    throw std::invalid_argument("map.max_range_m: expected a number > map.min_range_m");
  if (params.pixel_stride < 1 || params.pixel_stride > 16)
    throw std::invalid_argument("map.pixel_stride: expected an integer in [1, 16], got " +
                                std::to_string(params.pixel_stride));
  if (!(params.ray_merge_range_m >= 0.0))
    throw std::invalid_argument("map.ray_merge_range_m: expected a number >= 0");
  if (!(params.log_odds_min < params.occupied_threshold && params.occupied_threshold < params.log_odds_max))
    throw std::invalid_argument(
        "map.occupied_threshold: expected a number in (map.log_odds_min, map.log_odds_max)");
  if (!(params.log_odds_min < params.free_threshold && params.free_threshold <= params.occupied_threshold))
    throw std::invalid_argument(
        "map.free_threshold: expected a number in (map.log_odds_min, map.occupied_threshold]");
  return params;
}

}  // namespace

LocalMap::LocalMap(const MapParams& params)
    : params_(Checked(params)),
      win_(params.size_log2),
      field_(params.size_log2, params.truncation_m / params.resolution_m),
      projection_(params.min_range_m, params.max_range_m, params.resolution_m, params.pixel_stride),
      ends_(params.max_range_m, params.resolution_m),
      projective_free_(params.max_range_m, params.resolution_m, params.pixel_stride) {
  threshold_ = static_cast<float>(params.occupied_threshold);
  free_threshold_ = static_cast<float>(params.free_threshold);
  log_odds_.assign(win_.Cells(), 0.f);
  rays_.flags.assign(win_.Cells(), 0);
}

Eigen::Vector3i LocalMap::IndexOf(const Eigen::Vector3d& p_W) const {
  const double inv = 1.0 / params_.resolution_m;
  return {FloorToInt(p_W.x() * inv), FloorToInt(p_W.y() * inv), FloorToInt(p_W.z() * inv)};
}

Eigen::Vector3d LocalMap::CentreOf(const Eigen::Vector3i& i) const {
  return (i.cast<double>().array() + 0.5) * params_.resolution_m;
}

bool LocalMap::ContainsIndex(const Eigen::Vector3i& i) const { return win_.ContainsIndex(i); }

bool LocalMap::Contains(const Eigen::Vector3d& p_W) const { return ContainsIndex(IndexOf(p_W)); }

float LocalMap::LogOdds(const Eigen::Vector3i& i) const {
  ASAA_MAP_DEMAND(ContainsIndex(i));
  return log_odds_[Storage(i)];
}

float LocalMap::SquaredDistanceVoxels(const Eigen::Vector3i& i) const {
  ASAA_MAP_DEMAND(ContainsIndex(i));
  UpdateDistanceField();
  return field_.SquaredVoxels(Storage(i));
}

double LocalMap::DistanceAt(size_t s) const {
  const float e = field_.SquaredVoxels(s);
  if (!(e < field_.Truncation2())) return params_.truncation_m;
  return std::min(params_.truncation_m, std::sqrt(static_cast<double>(e)) * params_.resolution_m);
}

bool LocalMap::Distance(const Eigen::Vector3d& p_W, double* d) const {
  const Eigen::Vector3i i = IndexOf(p_W);
  if (!ContainsIndex(i)) return false;
  UpdateDistanceField();
  *d = DistanceAt(Storage(i));
  return true;
}

bool LocalMap::DistanceGradient(const Eigen::Vector3d& p_W, double* d, Eigen::Vector3d* grad) const {
  const Eigen::Vector3i i = IndexOf(p_W);
  if (!ContainsIndex(i)) return false;
  UpdateDistanceField();
  *d = DistanceAt(Storage(i));
  for (int a = 0; a < 3; ++a) {
    Eigen::Vector3i ip = i, im = i;
    ++ip[a];
    --im[a];
    const bool has_p = ContainsIndex(ip), has_m = ContainsIndex(im);
    const double dp = has_p ? DistanceAt(Storage(ip)) : *d;
    const double dm = has_m ? DistanceAt(Storage(im)) : *d;
    const double span = (has_p && has_m ? 2.0 : 1.0) * params_.resolution_m;
    (*grad)[a] = (has_p || has_m) ? (dp - dm) / span : 0.0;
  }
  return true;
}

void LocalMap::CopyOccupancy(OccupancyBits* out) const {
  out->origin = win_.origin;
  out->size_log2 = win_.log2;
  out->resolution_m = params_.resolution_m;
  // N^3 with N >= 4: whole words of 64 voxels; one pass, 4 voxels a compare
  const size_t words = log_odds_.size() / 64;
  out->bits.resize(words);
  const float* v = log_odds_.data();
  for (size_t w = 0; w < words; ++w, v += 64) {
    uint64_t word = 0;
#if defined(__SSE2__)
    const __m128 thr = _mm_set1_ps(threshold_);
    for (int q = 0; q < 16; ++q) {
      const auto m = static_cast<uint64_t>(_mm_movemask_ps(_mm_cmpgt_ps(_mm_loadu_ps(v + 4 * q), thr)));
      word |= m << (4 * q);
    }
#else
    for (int b = 0; b < 64; ++b) word |= static_cast<uint64_t>(v[b] > threshold_) << b;
#endif
    out->bits[w] = word;
  }
}

bool OccupancyBits::NearOccupied(const Eigen::Vector3d& p_W, int radius_vox) const {
  if (bits.empty()) return false;
  const int n = 1 << size_log2, mask = n - 1;
  const double inv = 1.0 / resolution_m;
  const Eigen::Vector3i c(static_cast<int>(std::floor(p_W.x() * inv)), static_cast<int>(std::floor(p_W.y() * inv)),
                          static_cast<int>(std::floor(p_W.z() * inv)));
  for (int dz = -radius_vox; dz <= radius_vox; ++dz)
    for (int dy = -radius_vox; dy <= radius_vox; ++dy)
      for (int dx = -radius_vox; dx <= radius_vox; ++dx) {
        const Eigen::Vector3i i = c + Eigen::Vector3i(dx, dy, dz);
        const Eigen::Vector3i r = i - origin;
        if ((r.array() < 0).any() || (r.array() >= n).any()) continue;
        const size_t s = static_cast<size_t>(i.x() & mask) | (static_cast<size_t>(i.y() & mask) << size_log2) |
                         (static_cast<size_t>(i.z() & mask) << (2 * size_log2));
        if ((bits[s >> 6] >> (s & 63)) & 1u) return true;
      }
  return false;
}

bool LocalMap::ObservedFree(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i i = IndexOf(p_W);
  return ContainsIndex(i) && log_odds_[Storage(i)] < free_threshold_;
}

bool LocalMap::IsOccupied(const Eigen::Vector3d& p_W) const {
  const Eigen::Vector3i i = IndexOf(p_W);
  return ContainsIndex(i) && Occupied(Storage(i));
}

void LocalMap::SetOccupied(const Eigen::Vector3d& p_W, bool occupied) {
  const Eigen::Vector3i i = IndexOf(p_W);
  if (!ContainsIndex(i)) return;
  const size_t s = Storage(i);
  const bool was = Occupied(s);
  log_odds_[s] = static_cast<float>(occupied ? params_.log_odds_max : params_.log_odds_min);
  if (was != occupied) field_.NoteChange(i, occupied);
}

void LocalMap::Clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.f);
  field_.Clear();
}

void LocalMap::ForEachOccupied(const std::function<void(const Eigen::Vector3d& centre_W)>& f) const {
  for (int z = win_.origin.z(); z < win_.origin.z() + win_.n; ++z)
    for (int y = win_.origin.y(); y < win_.origin.y() + win_.n; ++y)
      for (int x = win_.origin.x(); x < win_.origin.x() + win_.n; ++x)
        if (Occupied(Storage(x, y, z))) f(CentreOf({x, y, z}));
}

// clear (unknown, field at the cap) every voxel of the window whose index
// along `axis` is in [lo, hi]; an occupied one counts as freed, as its leaving
// changes the field of the voxels within reach that stay
void LocalMap::ClearSlab(int axis, int lo, int hi) {
  const size_t cells = log_odds_.size();
  const size_t stride = size_t{1} << (axis * win_.log2);
  for (int i = lo; i <= hi; ++i) {
    const size_t sa = static_cast<size_t>(i & win_.mask) * stride;
    // walk all storage cells with this coordinate along `axis`
    for (size_t base = 0; base < cells; base += stride * win_.n)
      for (size_t k = 0; k < stride; ++k) {
        const size_t st = base + sa + k;
        if (Occupied(st)) field_.NoteChange(win_.IndexOfStorage(st), false);
        log_odds_[st] = 0.f;
        field_.ClearSlot(st);
      }
  }
}

void LocalMap::Recenter(const Eigen::Vector3d& p_W) {
  const Eigen::Vector3i new_origin = IndexOf(p_W) - Eigen::Vector3i::Constant(win_.n / 2);
  const Eigen::Vector3i d = new_origin - win_.origin;
  if (d.isZero()) return;
  if ((d.array().abs() >= win_.n).any()) {
    win_.origin = new_origin;
    Clear();
    return;
  }
  // old indices that leave along each axis are cleared (the cells then hold
  // the entering ones: unknown, field at the cap)
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    const int leave_lo = d[a] > 0 ? win_.origin[a] : win_.origin[a] + win_.n + d[a];
    const int leave_hi = d[a] > 0 ? win_.origin[a] + d[a] - 1 : win_.origin[a] + win_.n - 1;
    ClearSlab(a, leave_lo, leave_hi);
  }
  win_.origin = new_origin;
  // entering voxels within reach of an occupied voxel need their field
  field_.NoteEntering(win_, d, Occupancy());
}

void LocalMap::InsertDepth(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                           const std::vector<Eigen::AlignedBox3d>& exclusion_W) {
  const CameraIntrinsics& K = depth.K;
  if (depth.depth_m.size() != static_cast<size_t>(K.width) * static_cast<size_t>(K.height))
    throw std::invalid_argument("LocalMap::InsertDepth: depth_m has " + std::to_string(depth.depth_m.size()) +
                                " values, expected width x height = " + std::to_string(K.width * K.height));

  // depth -> points -> end voxels (one per voxel; a hit wins over free-only)
  projection_.BeginFrame(depth, T_WC, exclusion_W);
  CollectEndVoxels(depth, T_WC);
  last_inserted_ends_ = ends_.Size();  // the cube's and the hash's
  if (params_.free_space == FreeSpace::kProjective) {
    // end voxels -> hits, the window's voxels in view -> misses -> log-odds
    FlagHits();
    projective_free_.FlagFree(K, T_WC, win_, &projection_, &rays_);
    last_projected_voxels_ = projective_free_.LastTested();
  } else {
    // end voxels -> rays -> log-odds
    CastRays(T_WC.translation());
  }
  ApplyFlags();
  ClearBoxes(exclusion_W);
}

// the end voxels of the frame's points, each once, into ends_: pixels on a
// grid of pixel_stride (plus the last row and column) are back-projected; a
// pixel between two grid pixels of its row (or, off the grid rows, of its
// column) whose keys are equal is taken to have that key (exact on a planar
// surface: the pixels' points lie on the segment between the two, inside the
// same convex voxel), any other is back-projected; a row's keys are inserted
// in column order
void LocalMap::CollectEndVoxels(const DepthImage& depth, const Eigen::Isometry3d& T_WC) {
  const int w_px = depth.K.width, h_px = depth.K.height;
  ends_.BeginFrame(IndexOf(T_WC.translation()), static_cast<size_t>(w_px) * h_px);
  if (w_px <= 0 || h_px <= 0) return;
  key_rows_.resize(3 * static_cast<size_t>(w_px));
  uint64_t* keys_lo = key_rows_.data();
  uint64_t* keys_hi = keys_lo + w_px;
  uint64_t* keys_mid = keys_hi + w_px;
  // the first grid row, then each band: its last grid row and the rows
  // between it and the one before
  projection_.GridRowKeys(0, keys_lo);
  ends_.InsertKeys(keys_lo, w_px);
  for (int v0 = 0; v0 < h_px - 1;) {
    const int v1 = std::min(v0 + params_.pixel_stride, h_px - 1);
    projection_.GridRowKeys(v1, keys_hi);
    ends_.InsertKeys(keys_hi, w_px);
    for (int v = v0 + 1; v < v1; ++v) {
      const int n = projection_.BetweenRowKeys(v, keys_lo, keys_hi, keys_mid);
      ends_.InsertKeys(keys_mid, n);
    }
    std::swap(keys_lo, keys_hi);
    v0 = v1;
  }
}

// one ray per end voxel from the camera at p_WC, flagging free / hit voxels
void LocalMap::CastRays(const Eigen::Vector3d& p_WC) {
  const double inv_res = 1.0 / params_.resolution_m;
  rays_.lo = Eigen::Vector3i::Constant(win_.n);
  rays_.hi = Eigen::Vector3i::Constant(-1);
  const Eigen::Vector3d s_vox = p_WC * inv_res;
  const double merge_vox = params_.ray_merge_range_m * inv_res;
  if (params_.ray_walk == RayWalk::kDda) {
    ray_ends_.clear();
    ends_.Drain([this](const Eigen::Vector3i& end, bool hit) { ray_ends_.push_back({end, hit}); });
    CastRaysDda(win_, s_vox, ray_ends_, merge_vox, &rays_, &ray_scratch_);
    return;
  }
  ends_.Drain([this, &s_vox, merge_vox](const Eigen::Vector3i& end, bool hit) {
    CastRay(win_, params_.ray_walk, s_vox, end, hit, MergeTau(s_vox, end, merge_vox), &rays_);
  });
}

// the hit end voxels inside the window flagged kRayHit (free-only ends flag
// nothing: their free space is projective_free_'s); the set drained
void LocalMap::FlagHits() {
  rays_.lo = Eigen::Vector3i::Constant(win_.n);
  rays_.hi = Eigen::Vector3i::Constant(-1);
  ends_.Drain([this](const Eigen::Vector3i& end, bool hit) {
    if (!hit || !win_.ContainsIndex(end)) return;
    const Eigen::Vector3i r = end - win_.origin;
    rays_.flags[win_.Relative(end)] |= kRayHit;
    rays_.lo = rays_.lo.cwiseMin(r);
    rays_.hi = rays_.hi.cwiseMax(r);
  });
}

namespace {

// the log-odds update of voxels whose flags are set (a hit wins over free)
struct LogOddsUpdate {
  float hit, miss, lo_min, lo_max, threshold;
  [[nodiscard]] float Of(float l, uint8_t f) const {
    return (f & kRayHit) ? std::min(l + hit, lo_max) : std::max(l + miss, lo_min);
  }
};

#if defined(ASAA_AVX2_TARGET)
// Of for eight voxels at once, their log-odds l contiguous, their flags and
// stamps (or none) read and cleared: the same float adds and selects
// (std::min(x, m) is m < x ? m : x); returns the voxels whose occupancy
// changed (bit i: voxel i), *was their occupancy before
ASAA_AVX2_FN unsigned UpdateEight(const LogOddsUpdate& u, uint8_t* flags, uint16_t* stamp, float* l,
                                  unsigned* was) {
  __m256i f = _mm256_cvtepu8_epi32(_mm_loadl_epi64(reinterpret_cast<const __m128i*>(flags)));
  _mm_storel_epi64(reinterpret_cast<__m128i*>(flags), _mm_setzero_si128());
  if (stamp != nullptr) {
    const __m128i s = _mm_loadu_si128(reinterpret_cast<const __m128i*>(stamp));
    const __m256i none = _mm256_set1_epi32(kNoStamp);
    const __m256i stamped =
        _mm256_andnot_si256(_mm256_cmpeq_epi32(_mm256_cvtepu16_epi32(s), none), _mm256_set1_epi32(kRayFree));
    f = _mm256_or_si256(f, stamped);
    _mm_storeu_si128(reinterpret_cast<__m128i*>(stamp), _mm_set1_epi16(static_cast<int16_t>(kNoStamp)));
  }
  const __m256i zero = _mm256_setzero_si256();
  const __m256 any = _mm256_castsi256_ps(_mm256_xor_si256(_mm256_cmpeq_epi32(f, zero), _mm256_set1_epi32(-1)));
  const __m256 hit = _mm256_castsi256_ps(_mm256_cmpgt_epi32(_mm256_and_si256(f, _mm256_set1_epi32(kRayHit)), zero));
  const __m256 old = _mm256_loadu_ps(l);
  const __m256 up = _mm256_min_ps(_mm256_set1_ps(u.lo_max), _mm256_add_ps(old, _mm256_set1_ps(u.hit)));
  const __m256 down = _mm256_max_ps(_mm256_set1_ps(u.lo_min), _mm256_add_ps(old, _mm256_set1_ps(u.miss)));
  const __m256 next = _mm256_blendv_ps(old, _mm256_blendv_ps(down, up, hit), any);
  _mm256_storeu_ps(l, next);
  const __m256 thr = _mm256_set1_ps(u.threshold);
  const unsigned w = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(old, thr, _CMP_GT_OQ)));
  const unsigned n = static_cast<unsigned>(_mm256_movemask_ps(_mm256_cmp_ps(next, thr, _CMP_GT_OQ)));
  *was = w;
  return w ^ n;
}
#endif

}  // namespace

// one log-odds update per flagged voxel (hit wins over free; free also
// where stamped), in memory order over the box of the flags, 8 flags at a
// time (eight at once with AVX2 where their storage is contiguous); the
// flags and stamps cleared
void LocalMap::ApplyFlags() {
  const LogOddsUpdate update{static_cast<float>(params_.log_odds_hit), static_cast<float>(params_.log_odds_miss),
                             static_cast<float>(params_.log_odds_min), static_cast<float>(params_.log_odds_max),
                             threshold_};
#if defined(ASAA_AVX2_TARGET)
  const bool avx2 = CpuHasAvx2() && !scalar_update_;
#endif
  const bool stamped = rays_.stamped;
  rays_.stamped = false;
  for (int rz = rays_.lo.z(); rz <= rays_.hi.z(); ++rz)
    for (int ry = rays_.lo.y(); ry <= rays_.hi.y(); ++ry) {
      const size_t rel = Relative(win_.origin + Eigen::Vector3i(0, ry, rz));
      uint8_t* row = rays_.flags.data() + rel;
      uint16_t* stamp_row = stamped ? rays_.stamp.data() + rel : nullptr;
      const size_t syz = Storage(0, win_.origin.y() + ry, win_.origin.z() + rz);
      for (int rx = rays_.lo.x(); rx <= rays_.hi.x(); ++rx) {
        if (rx + 8 <= rays_.hi.x() + 1 && (rx & 7) == 0) {
          uint64_t word = 0;
          std::memcpy(&word, row + rx, sizeof word);
          if (stamped) {
            uint64_t s[2];
            std::memcpy(s, stamp_row + rx, sizeof s);
            word |= ~(s[0] & s[1]);  // 0 when all 8 are kNoStamp
          }
          if (word == 0) {
            rx += 7;
            continue;
          }
#if defined(ASAA_AVX2_TARGET)
          const int sx = (win_.origin.x() + rx) & win_.mask;
          if (avx2 && sx + 8 <= win_.n) {
            unsigned was = 0;
            unsigned changed = UpdateEight(update, row + rx, stamp_row != nullptr ? stamp_row + rx : nullptr,
                                           log_odds_.data() + (syz | static_cast<size_t>(sx)), &was);
            for (; changed != 0; changed &= changed - 1) {
              const int i = __builtin_ctz(changed);
              field_.NoteChange(win_.origin + Eigen::Vector3i(rx + i, ry, rz), ((was >> i) & 1u) == 0);
            }
            rx += 7;
            continue;
          }
#endif
        }
        uint8_t f = row[rx];
        if (stamped && stamp_row[rx] != kNoStamp) {
          f |= kRayFree;
          stamp_row[rx] = kNoStamp;
        }
        if (f == 0) continue;
        row[rx] = 0;
        const size_t st = syz | static_cast<size_t>((win_.origin.x() + rx) & win_.mask);
        const bool was = Occupied(st);
        float& l = log_odds_[st];
        l = update.Of(l, f);
        if (Occupied(st) != was) field_.NoteChange(win_.origin + Eigen::Vector3i(rx, ry, rz), !was);
      }
    }
}

// voxels inside the pedestrians' boxes are set free (Sec. III-E)
void LocalMap::ClearBoxes(const std::vector<Eigen::AlignedBox3d>& exclusion_W) {
  const double inv_res = 1.0 / params_.resolution_m;
  const float lo_min = static_cast<float>(params_.log_odds_min);
  const Eigen::Vector3i win_hi = win_.origin + Eigen::Vector3i::Constant(win_.n - 1);
  for (const auto& box : exclusion_W) {
    if (box.isEmpty()) continue;
    // voxels whose centre lies in the box
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::ceil(box.min()[a] * inv_res - 0.5));
      hi[a] = FloorToInt(box.max()[a] * inv_res - 0.5);
    }
    lo = lo.cwiseMax(win_.origin);
    hi = hi.cwiseMin(win_hi);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const size_t st = Storage(x, y, z);
          const bool was = Occupied(st);
          log_odds_[st] = lo_min;  // observed free, as the authors' removePointCloud
          if (was) field_.NoteChange(Eigen::Vector3i(x, y, z), false);
        }
  }
}

void LocalMap::UpdateDistanceField() const {
  if (field_.Pending()) field_.Update(win_, Occupancy());
}

void LocalMap::RecomputeDistanceField() {
  field_.MarkAllDirty();
  UpdateDistanceField();
}

std::vector<Eigen::AlignedBox3d> ExclusionBoxes(const std::vector<ObstaclePrediction>& obstacles, double t,
                                                const MapParams& params) {
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(obstacles.size());
  const Eigen::Vector3d half = 0.5 * params.clear_box_m;
  for (const auto& o : obstacles) {
    if (t - o.last_seen_s > params.clear_box_max_age_s) continue;
    const Eigen::Vector3d c = o.CentreAt(t);
    boxes.emplace_back(c - half, c + half);
  }
  return boxes;
}

}  // namespace asaa::core
