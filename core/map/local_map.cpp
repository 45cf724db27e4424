#include "core/map/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <stdexcept>
#include <string>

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

// floor without a libm call (x within int range)
inline int FloorToInt(double x) {
  const int i = static_cast<int>(x);
  return i - static_cast<int>(x < static_cast<double>(i));  // branch free: the sign varies a lot
}

// endpoint key: 21 bits per axis, offset so negative indices pack
uint64_t PackKey(const Eigen::Vector3i& i) {
  constexpr int64_t kOff = 1 << 20;
  constexpr uint64_t kM = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(i.x() + kOff) & kM) | ((static_cast<uint64_t>(i.y() + kOff) & kM) << 21) |
         ((static_cast<uint64_t>(i.z() + kOff) & kM) << 42);
}

Eigen::Vector3i UnpackKey(uint64_t k) {
  constexpr int kOff = 1 << 20;
  constexpr uint64_t kM = (uint64_t{1} << 21) - 1;
  return {static_cast<int>(k & kM) - kOff, static_cast<int>((k >> 21) & kM) - kOff,
          static_cast<int>((k >> 42) & kM) - kOff};
}

uint64_t HashKey(uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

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
  if (params.ray_walk != "dda" && params.ray_walk != "bresenham")
    throw std::invalid_argument("map.ray_walk: expected one of dda, bresenham, got " + params.ray_walk);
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
      field_(params.size_log2, params.truncation_m / params.resolution_m) {
  threshold_ = static_cast<float>(params.occupied_threshold);
  free_threshold_ = static_cast<float>(params.free_threshold);
  bresenham_ = params.ray_walk == "bresenham";
  // the cube of possible end voxels around the camera voxel (side^3 bits, at
  // most 2^24: side <= 256, a coordinate in 8 bits)
  const int reach_end = static_cast<int>(std::ceil(params.max_range_m / params.resolution_m)) + 2;
  end_side_ = 2 * reach_end + 1;
  if (static_cast<double>(end_side_) * end_side_ * end_side_ > static_cast<double>(1 << 24)) end_side_ = 0;
  const size_t end_words = (static_cast<size_t>(end_side_) * end_side_ * end_side_ + 63) / 64;
  end_bits_.assign(end_words, 0);
  end_hit_bits_.assign(end_words, 0);
  log_odds_.assign(win_.Cells(), 0.f);
  flags_.assign(win_.Cells(), 0);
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
  *d = DistanceAt(Storage(i));
  return true;
}

bool LocalMap::DistanceGradient(const Eigen::Vector3d& p_W, double* d, Eigen::Vector3d* grad) const {
  const Eigen::Vector3i i = IndexOf(p_W);
  if (!ContainsIndex(i)) return false;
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

// walk the voxels of the segment from s (voxel units) to the centre of voxel
// `end`, clipped to the map box, from the far end toward s; flag the far voxel
// as a hit (when `hit` and it is `end`) or free, every other one free; with
// merge_tau < 1 the walk stops at the first voxel already freed this frame
// that it enters past line parameter merge_tau (1 at s, 0 at the end centre)
void LocalMap::CastRay(const Eigen::Vector3d& s, const Eigen::Vector3i& end, bool hit, double merge_tau) {
  const Eigen::Vector3d e = end.cast<double>().array() + 0.5;
  const Eigen::Vector3d dir = e - s;
  const bool end_inside = ContainsIndex(end);
  // clip the segment to the map box: none to do with s and the end voxel's
  // centre inside it (every axis' entry parameter is then <= 0 and its exit
  // one >= 1, rounding included, as the centre is half a voxel inside)
  const bool s_inside = (s.array() >= win_.origin.cast<double>().array()).all() &&
                        (s.array() < (win_.origin.array() + win_.n).cast<double>()).all();
  double t0 = 0.0, t1 = 1.0;
  if (!(s_inside && end_inside)) {
    for (int a = 0; a < 3; ++a) {
      const double lo = win_.origin[a], hi = win_.origin[a] + win_.n;
      if (std::abs(dir[a]) < 1e-12) {
        if (s[a] < lo || s[a] >= hi) return;
        continue;
      }
      double ta = (lo - s[a]) / dir[a], tb = (hi - s[a]) / dir[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    if (t0 > t1) return;
  }
  const Eigen::Vector3i lo_i = win_.origin;
  const Eigen::Vector3i hi_i = win_.origin + Eigen::Vector3i::Constant(win_.n - 1);
  auto clamp_floor = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3i i(FloorToInt(p.x()), FloorToInt(p.y()), FloorToInt(p.z()));
    return Eigen::Vector3i(i.cwiseMax(lo_i).cwiseMin(hi_i));
  };
  const Eigen::Vector3i first = clamp_floor(s + t0 * dir);  // camera side
  const Eigen::Vector3i c = end_inside ? end : clamp_floor(s + t1 * dir);  // far side, the walk's start
  // the box of voxels flagged this frame
  const Eigen::Vector3i rc = c - win_.origin, rf = first - win_.origin;
  flag_lo_ = flag_lo_.cwiseMin(rc.cwiseMin(rf));
  flag_hi_ = flag_hi_.cwiseMax(rc.cwiseMax(rf));
  flags_[Relative(c)] |= (end_inside && hit) ? kHit : kFree;
  if (bresenham_) {
    WalkBresenham(c, first, merge_tau);
    return;
  }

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
    inc[k] = step * (ptrdiff_t{1} << (k * win_.log2));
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
  uint8_t* flags = flags_.data();
  size_t st = Relative(c);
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
    if ((f & kFree) && ta > merge_fix) break;
    flags[st] = f | kFree;
  }
}

// 3-D Bresenham from voxel `far` (already flagged) to voxel `near`, both in
// the map, as the authors' ewok insertFreeBresenham3D: one voxel per step
// along the axis of the largest difference, the others following their error
// terms, ending exactly at `near`; each voxel flagged free. With merge_tau < 1
// the walk stops at the first voxel already freed this frame past step
// merge_tau x steps (the line parameter, 1 at the camera)
void LocalMap::WalkBresenham(const Eigen::Vector3i& far, const Eigen::Vector3i& near, double merge_tau) {
  const Eigen::Vector3i d = near - far;
  const Eigen::Vector3i len = d.cwiseAbs();
  int major = 0;  // ties go to the lowest axis, as ewok's (l >= m && l >= n) chain
  if (len[1] > len[major]) major = 1;
  if (len[2] > len[major]) major = 2;
  const int a = (major + 1) % 3, b = (major + 2) % 3;
  auto inc = [&](int k) -> ptrdiff_t {
    return (d[k] < 0 ? -1 : 1) * (ptrdiff_t{1} << (k * win_.log2));
  };
  const int l = len[major];
  const ptrdiff_t inc_m = inc(major), inc_a = inc(a), inc_b = inc(b);
  const int l2 = 2 * l, a2 = 2 * len[a], b2 = 2 * len[b];
  int err_a = a2 - l, err_b = b2 - l;
  const int merge_step = merge_tau < 1.0 ? static_cast<int>(merge_tau * l) : l;
  uint8_t* flags = flags_.data();
  size_t st = Relative(far);
  for (int i = 1; i <= l; ++i) {
    // ewok's order: the minor axes move (on a positive error), then the major one
    const bool move_a = err_a > 0, move_b = err_b > 0;
    st += inc_m + (move_a ? inc_a : 0) + (move_b ? inc_b : 0);
    err_a += a2 - (move_a ? l2 : 0);
    err_b += b2 - (move_b ? l2 : 0);
    const uint8_t f = flags[st];
    if ((f & kFree) && i > merge_step) break;
    flags[st] = f | kFree;
  }
}

// slot of key in the endpoint hash, inserted (and listed) when new
size_t LocalMap::EndpointSlot(uint64_t key) {
  if (2 * (endpoints_.size() + 1) > hash_keys_.size()) GrowEndpointHash();
  const size_t cap = hash_keys_.size();
  size_t slot = HashKey(key) & (cap - 1);
  while (hash_stamp_[slot] == hash_gen_ && hash_keys_[slot] != key) slot = (slot + 1) & (cap - 1);
  if (hash_stamp_[slot] != hash_gen_) {
    hash_stamp_[slot] = hash_gen_;
    hash_keys_[slot] = key;
    hash_hit_[slot] = 0;
    endpoints_.push_back(static_cast<uint32_t>(slot));
  }
  return slot;
}

// double the endpoint hash, keeping this generation's entries in their order
void LocalMap::GrowEndpointHash() {
  std::vector<uint64_t> keys;
  std::vector<uint8_t> hits;
  keys.reserve(endpoints_.size());
  hits.reserve(endpoints_.size());
  for (const uint32_t s : endpoints_) {
    keys.push_back(hash_keys_[s]);
    hits.push_back(hash_hit_[s]);
  }
  const size_t cap = 2 * hash_keys_.size();
  hash_keys_.assign(cap, 0);
  hash_stamp_.assign(cap, 0);
  hash_hit_.assign(cap, 0);
  hash_gen_ = 1;
  endpoints_.clear();
  for (size_t k = 0; k < keys.size(); ++k) {
    size_t slot = HashKey(keys[k]) & (cap - 1);
    while (hash_stamp_[slot] == hash_gen_) slot = (slot + 1) & (cap - 1);
    hash_stamp_[slot] = hash_gen_;
    hash_keys_[slot] = keys[k];
    hash_hit_[slot] = hits[k];
    endpoints_.push_back(static_cast<uint32_t>(slot));
  }
}

void LocalMap::InsertDepth(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                           const std::vector<Eigen::AlignedBox3d>& exclusion_W) {
  const CameraIntrinsics& K = depth.K;
  if (depth.depth_m.size() != static_cast<size_t>(K.width) * static_cast<size_t>(K.height))
    throw std::invalid_argument("LocalMap::InsertDepth: depth_m has " + std::to_string(depth.depth_m.size()) +
                                " values, expected width x height = " + std::to_string(K.width * K.height));

  // a new generation empties the endpoint hash
  if (hash_keys_.empty()) {
    hash_keys_.assign(size_t{1} << 14, 0);
    hash_stamp_.assign(hash_keys_.size(), 0);
    hash_hit_.assign(hash_keys_.size(), 0);
    hash_gen_ = 0;
  }
  if (++hash_gen_ == 0) {
    std::fill(hash_stamp_.begin(), hash_stamp_.end(), 0);
    hash_gen_ = 1;
  }
  endpoints_.clear();

  // depth -> points -> end voxels (one per voxel; a hit wins over free-only)
  PrepareColumns(K, T_WC.linear());
  PruneBoxes(K, T_WC, exclusion_W);
  const size_t n_ends = CollectEndVoxels(depth, T_WC);
  last_inserted_ends_ = n_ends + endpoints_.size();  // the cube's and the hash's
  CastRays(T_WC.translation(), n_ends);
  ApplyFlags();
  ClearBoxes(exclusion_W);
}

// the per-column and per-pixel tables of back-projection for intrinsics K
// and camera rotation R_WC
void LocalMap::PrepareColumns(const CameraIntrinsics& K, const Eigen::Matrix3d& R_WC) {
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
        far_scale_[static_cast<size_t>(v) * w_px + u] = params_.max_range_m / std::sqrt(row_q + col_a2_[u]);
    }
  }
}

// rects_: the exclusion boxes a hit point can lie in, with their pixel rectangles
void LocalMap::PruneBoxes(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC,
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
    const double reach2 = (params_.max_range_m + 1e-6) * (params_.max_range_m + 1e-6);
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
      BoxRect r{&box, 0, w_px - 1, 0, h_px - 1};
      double u_lo = std::numeric_limits<double>::infinity(), u_hi = -u_lo, v_lo = u_lo, v_hi = -u_lo;
      bool front = finite_k;
      bool behind = true;
      for (int c = 0; c < 8; ++c) {
        const Eigen::Vector3d corner(c & 1 ? box.max().x() : box.min().x(), c & 2 ? box.max().y() : box.min().y(),
                                     c & 4 ? box.max().z() : box.min().z());
        const Eigen::Vector3d p_C = R_WC.transpose() * (corner - p_WC);
        behind = behind && p_C.x() < -1e-6;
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

// the end voxels of the frame's points, deduplicated, listed in ends_ (their
// count returned; end_lo_ set) and endpoints_ (those outside the cube)
size_t LocalMap::CollectEndVoxels(const DepthImage& depth, const Eigen::Isometry3d& T_WC) {
  const CameraIntrinsics& K = depth.K;
  const Eigen::Matrix3d R_WC = T_WC.linear();
  const Eigen::Vector3d p_WC = T_WC.translation();
  const double inv_res = 1.0 / params_.resolution_m;
  const double min_r2 = params_.min_range_m * params_.min_range_m;
  const double max_r2 = params_.max_range_m * params_.max_range_m;
  const int w_px = K.width, h_px = K.height;
  // the end voxel key of pixel (u, v) (kHitBit set for a hit), kNoKey without one
  constexpr uint64_t kHitBit = uint64_t{1} << 63;
  constexpr uint64_t kNoKey = ~uint64_t{0};
  Eigen::Vector3d row_dir = Eigen::Vector3d::Zero();
  double row_q = 1.0;
  const double* row_far = far_scale_.data();  // far_scale_ of the row
  std::vector<const BoxRect*>& row_rects = row_rects_;  // the rectangles holding the row
  int row_u_lo = 0, row_u_hi = -1;                       // the span of their columns
  auto set_row = [&](int v) {
    const double b = -(v + 0.5 - K.cy) / K.fy;
    row_dir = R_WC.col(0) + b * R_WC.col(2);
    row_q = 1.0 + b * b;
    row_far = far_scale_.data() + static_cast<size_t>(v) * w_px;
    row_rects.clear();
    row_u_lo = w_px;
    row_u_hi = -1;
    for (const BoxRect& r : rects_)
      if (v >= r.v0 && v <= r.v1) {
        row_rects.push_back(&r);
        row_u_lo = std::min(row_u_lo, r.u0);
        row_u_hi = std::max(row_u_hi, r.u1);
      }
  };
  // (branch light: depth noise and dropouts make the outcome of a test at
  // one pixel a poor guess of the next one's)
  auto pixel_key = [&](const float* row, int u) -> uint64_t {
    const double dep_in = row[u];
    const bool valid = dep_in > 0.0 && dep_in < std::numeric_limits<double>::infinity();
    const double dep = valid ? dep_in : 0.0;
    // squared range, then the point (clipped to max range: free space only)
    const double q = row_q + col_a2_[u];
    const double r2 = dep * dep * q;
    const bool in_range = r2 <= max_r2;
    const bool hit = valid && in_range;
    double scale = dep;
    if (!in_range) scale = row_far[u];
    const Eigen::Vector3d p_W(p_WC.x() + scale * (row_dir.x() + col_x_[u]),
                              p_WC.y() + scale * (row_dir.y() + col_y_[u]),
                              p_WC.z() + scale * (row_dir.z() + col_z_[u]));
    bool keep = valid && !(r2 < min_r2);
    if (hit && u >= row_u_lo && u <= row_u_hi)
      for (const BoxRect* r : row_rects)
        if (u >= r->u0 && u <= r->u1 && r->box->contains(p_W)) keep = false;
    const Eigen::Vector3i idx(FloorToInt(p_W.x() * inv_res), FloorToInt(p_W.y() * inv_res),
                              FloorToInt(p_W.z() * inv_res));
    const uint64_t key = PackKey(idx) | (hit ? kHitBit : 0);
    return keep ? key : kNoKey;
  };
  // end voxels are deduplicated in a bit set over the cube of voxels within
  // max range of the camera (the endpoint hash for any outside it, or for all
  // when the cube is too large), listed in the order first seen
  const Eigen::Vector3i cam_i(FloorToInt(p_WC.x() * inv_res), FloorToInt(p_WC.y() * inv_res),
                              FloorToInt(p_WC.z() * inv_res));
  end_lo_ = cam_i - Eigen::Vector3i::Constant(end_side_ / 2);
  const unsigned side = static_cast<unsigned>(end_side_);
  uint64_t* end_bits = end_bits_.data();
  uint64_t* hit_bits = end_hit_bits_.data();
  // room for every distinct end voxel, plus the slot a repeated one is written to
  const size_t ends_cap =
      std::min(static_cast<size_t>(w_px) * h_px, static_cast<size_t>(side) * side * side + 1);
  if (ends_.size() < ends_cap) ends_.resize(ends_cap);
  uint32_t* ends = ends_.data();
  size_t n_ends = 0;
  // the keys of one row in order (branch free in the cube: a repeated key
  // sets the bits it has set, and is listed past the end of the list); a key
  // equal to the one before changes nothing and is skipped
  auto insert_keys = [&](const uint64_t* keys, int n) {
    uint64_t last = kNoKey;
    for (int j = 0; j < n; ++j) {
      const uint64_t key = keys[j];
      if (key == last) continue;
      last = key;
      if (key == kNoKey) continue;
      const uint64_t k = key & ~kHitBit;
      const Eigen::Vector3i c = UnpackKey(k) - end_lo_;
      if (static_cast<unsigned>(c.x()) < side && static_cast<unsigned>(c.y()) < side &&
          static_cast<unsigned>(c.z()) < side) {
        const uint32_t e = static_cast<uint32_t>(c.x()) +
                           side * (static_cast<uint32_t>(c.y()) + side * static_cast<uint32_t>(c.z()));
        const uint64_t word = end_bits[e >> 6];
        const uint64_t bit = uint64_t{1} << (e & 63);
        ends[n_ends] = static_cast<uint32_t>(c.x()) | (static_cast<uint32_t>(c.y()) << 8) |
                       (static_cast<uint32_t>(c.z()) << 16);
        n_ends += (word & bit) == 0;
        end_bits[e >> 6] = word | bit;
        hit_bits[e >> 6] |= (key >> 63) << (e & 63);
      } else {
        const size_t slot = EndpointSlot(k);
        if (key & kHitBit) hash_hit_[slot] = 1;
      }
    }
  };

  // pixels on a grid of pixel_stride (plus the last row and column) are
  // back-projected; a pixel between two grid pixels of its row (or, off the
  // grid rows, of its column) whose keys are equal is taken to have that key
  // (exact on a planar surface: the pixels' points lie on the segment between
  // the two, inside the same convex voxel), any other is back-projected. The
  // columns to back-project are listed first (branch free), then their keys
  // computed, then the row's keys inserted in column order
  const int stride = params_.pixel_stride;
  row_keys_.resize(3 * static_cast<size_t>(w_px));
  row_cols_.resize(static_cast<size_t>(w_px));
  uint64_t* keys_lo = row_keys_.data();
  uint64_t* keys_hi = keys_lo + w_px;
  uint64_t* keys_mid = keys_hi + w_px;
  int* cols = row_cols_.data();
  auto grid_row = [&](int v, uint64_t* keys) {
    const float* row = depth.depth_m.data() + static_cast<size_t>(v) * w_px;
    set_row(v);
    // the grid columns, then those between two whose keys differ
    for (int a = 0; a < w_px - 1; a += stride) keys[a] = pixel_key(row, a);
    keys[w_px - 1] = pixel_key(row, w_px - 1);
    int n = 0;
    for (int a = 0; a < w_px - 1; a += stride) {
      const int b = std::min(a + stride, w_px - 1);
      const uint64_t ka = keys[a];
      const bool differ = ka != keys[b];
      for (int u = a + 1; u < b; ++u) {
        keys[u] = ka;
        cols[n] = u;
        n += differ;
      }
    }
    for (int j = 0; j < n; ++j) keys[cols[j]] = pixel_key(row, cols[j]);
    insert_keys(keys, w_px);
  };
  if (w_px > 0 && h_px > 0) {
    grid_row(0, keys_lo);
    for (int v0 = 0; v0 < h_px - 1;) {
      const int v1 = std::min(v0 + stride, h_px - 1);
      grid_row(v1, keys_hi);
      for (int v = v0 + 1; v < v1; ++v) {
        const float* row = depth.depth_m.data() + static_cast<size_t>(v) * w_px;
        set_row(v);
        int n = 0;
        for (int u = 0; u < w_px; ++u) {
          cols[n] = u;
          n += keys_lo[u] != keys_hi[u];
        }
        for (int j = 0; j < n; ++j) keys_mid[j] = pixel_key(row, cols[j]);
        insert_keys(keys_mid, n);
      }
      std::swap(keys_lo, keys_hi);
      v0 = v1;
    }
  }
  return n_ends;
}

// one ray per end voxel (the first n_ends of ends_, then endpoints_) from the
// camera at p_WC, flagging free / hit voxels; the cube's bits cleared
void LocalMap::CastRays(const Eigen::Vector3d& p_WC, size_t n_ends) {
  const double inv_res = 1.0 / params_.resolution_m;
  const unsigned side = static_cast<unsigned>(end_side_);
  uint64_t* end_bits = end_bits_.data();
  uint64_t* hit_bits = end_hit_bits_.data();
  const uint32_t* ends = ends_.data();
  flag_lo_ = Eigen::Vector3i::Constant(win_.n);
  flag_hi_ = Eigen::Vector3i::Constant(-1);
  const Eigen::Vector3d s_vox = p_WC * inv_res;
  const double merge_vox = params_.ray_merge_range_m * inv_res;
  auto cast = [&](const Eigen::Vector3i& end, bool hit) {
    // the line parameter past which this ray is within the merge range of the camera
    const double len = ((end.cast<double>().array() + 0.5).matrix() - s_vox).norm();
    const double merge_tau = merge_vox > 0.0 ? std::max(0.0, 1.0 - merge_vox / std::max(len, 1e-9)) : 1.0;
    CastRay(s_vox, end, hit, merge_tau);
  };
  for (size_t j = 0; j < n_ends; ++j) {
    const Eigen::Vector3i ce(static_cast<int>(ends[j] & 255), static_cast<int>((ends[j] >> 8) & 255),
                             static_cast<int>(ends[j] >> 16));
    const uint32_t e = static_cast<uint32_t>(ce.x()) +
                       side * (static_cast<uint32_t>(ce.y()) + side * static_cast<uint32_t>(ce.z()));
    const Eigen::Vector3i end = end_lo_ + ce;
    const uint64_t bit = uint64_t{1} << (e & 63);
    cast(end, (hit_bits[e >> 6] & bit) != 0);
    end_bits[e >> 6] &= ~bit;
    hit_bits[e >> 6] &= ~bit;
  }
  for (const uint32_t slot : endpoints_) cast(UnpackKey(hash_keys_[slot]), hash_hit_[slot] != 0);
}

// one log-odds update per flagged voxel (hit wins over free), in memory
// order over the box of the flags, 8 flags at a time; the flags cleared
void LocalMap::ApplyFlags() {
  const float hit_lo = static_cast<float>(params_.log_odds_hit);
  const float miss_lo = static_cast<float>(params_.log_odds_miss);
  const float lo_min = static_cast<float>(params_.log_odds_min);
  const float lo_max = static_cast<float>(params_.log_odds_max);
  for (int rz = flag_lo_.z(); rz <= flag_hi_.z(); ++rz)
    for (int ry = flag_lo_.y(); ry <= flag_hi_.y(); ++ry) {
      uint8_t* row = flags_.data() + Relative(win_.origin + Eigen::Vector3i(0, ry, rz));
      const size_t syz = Storage(0, win_.origin.y() + ry, win_.origin.z() + rz);
      for (int rx = flag_lo_.x(); rx <= flag_hi_.x(); ++rx) {
        if (rx + 8 <= flag_hi_.x() + 1 && (rx & 7) == 0) {
          uint64_t word = 0;
          std::memcpy(&word, row + rx, sizeof word);
          if (word == 0) {
            rx += 7;
            continue;
          }
        }
        const uint8_t f = row[rx];
        if (f == 0) continue;
        row[rx] = 0;
        const size_t st = syz | static_cast<size_t>((win_.origin.x() + rx) & win_.mask);
        const bool was = Occupied(st);
        float& l = log_odds_[st];
        l = (f & kHit) ? std::min(l + hit_lo, lo_max) : std::max(l + miss_lo, lo_min);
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

void LocalMap::UpdateDistanceField() { field_.Update(win_, Occupancy()); }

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
