#include "core/local_map.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <stdexcept>
#include <string>

namespace asaa::core {

namespace {

constexpr float kInf = std::numeric_limits<float>::infinity();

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
  return x < static_cast<double>(i) ? i - 1 : i;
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

}  // namespace

void LocalMap::Box::Extend(const Eigen::Vector3i& i) {
  if (Empty()) {
    lo = hi = i;
  } else {
    lo = lo.cwiseMin(i);
    hi = hi.cwiseMax(i);
  }
}

void LocalMap::Box::Extend(const Box& b) {
  if (b.Empty()) return;
  Extend(b.lo);
  Extend(b.hi);
}

LocalMap::LocalMap(const MapParams& params) : params_(params) {
  if (params.size_log2 < 2 || params.size_log2 > 9)
    throw std::invalid_argument("map.size_log2: expected an integer in [2, 9], got " +
                                std::to_string(params.size_log2));
  if (!(params.resolution_m > 0.0))
    throw std::invalid_argument("map.resolution_m: expected a number > 0");
  if (!(params.truncation_m > 0.0))
    throw std::invalid_argument("map.truncation_m: expected a number > 0");
  if (!(params.max_range_m > params.min_range_m))
    throw std::invalid_argument("map.max_range_m: expected a number > map.min_range_m");
  if (!(params.log_odds_min < params.occupied_threshold && params.occupied_threshold < params.log_odds_max))
    throw std::invalid_argument(
        "map.occupied_threshold: expected a number in (map.log_odds_min, map.log_odds_max)");
  log2_ = params.size_log2;
  n_ = 1 << log2_;
  mask_ = n_ - 1;
  const double t_vox = params.truncation_m / params.resolution_m;
  trunc_vox_ = static_cast<int>(std::ceil(t_vox));
  trunc2_vox_ = static_cast<float>(t_vox * t_vox);
  threshold_ = static_cast<float>(params.occupied_threshold);
  const size_t cells = size_t{1} << (3 * log2_);
  log_odds_.assign(cells, 0.f);
  edt2_.assign(cells, kInf);
  tmp2_.assign(cells, kInf);
  flags_.assign(cells, 0);
  row_f_.assign(n_, 0.f);
  row_out_.assign(n_, 0.f);
  env_v_.assign(n_, 0);
  env_z_.assign(n_ + 1, 0.f);
  row_near_.assign(n_, 0.f);
  off_x_.assign(n_, 0);
  off_y_.assign(n_, 0);
}

Eigen::Vector3i LocalMap::IndexOf(const Eigen::Vector3d& p_W) const {
  const double inv = 1.0 / params_.resolution_m;
  return {FloorToInt(p_W.x() * inv), FloorToInt(p_W.y() * inv), FloorToInt(p_W.z() * inv)};
}

Eigen::Vector3d LocalMap::CentreOf(const Eigen::Vector3i& i) const {
  return (i.cast<double>().array() + 0.5) * params_.resolution_m;
}

bool LocalMap::ContainsIndex(const Eigen::Vector3i& i) const {
  const Eigen::Vector3i r = i - origin_;
  return static_cast<unsigned>(r.x()) < static_cast<unsigned>(n_) &&
         static_cast<unsigned>(r.y()) < static_cast<unsigned>(n_) &&
         static_cast<unsigned>(r.z()) < static_cast<unsigned>(n_);
}

bool LocalMap::Contains(const Eigen::Vector3d& p_W) const { return ContainsIndex(IndexOf(p_W)); }

Eigen::Vector3i LocalMap::IndexOfStorage(size_t s) const {
  const int sx = static_cast<int>(s) & mask_;
  const int sy = static_cast<int>(s >> log2_) & mask_;
  const int sz = static_cast<int>(s >> (2 * log2_));
  return {origin_.x() + ((sx - origin_.x()) & mask_), origin_.y() + ((sy - origin_.y()) & mask_),
          origin_.z() + ((sz - origin_.z()) & mask_)};
}

float LocalMap::LogOdds(const Eigen::Vector3i& i) const {
  ASAA_MAP_DEMAND(ContainsIndex(i));
  return log_odds_[Storage(i)];
}

float LocalMap::SquaredDistanceVoxels(const Eigen::Vector3i& i) const {
  ASAA_MAP_DEMAND(ContainsIndex(i));
  return edt2_[Storage(i)];
}

double LocalMap::DistanceAt(size_t s) const {
  const float e = edt2_[s];
  if (!(e < trunc2_vox_)) return params_.truncation_m;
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
  if (was != occupied) dirty_.Extend(i);
}

void LocalMap::Clear() {
  std::fill(log_odds_.begin(), log_odds_.end(), 0.f);
  std::fill(edt2_.begin(), edt2_.end(), kInf);
  dirty_ = Box();
}

void LocalMap::ForEachOccupied(const std::function<void(const Eigen::Vector3d& centre_W)>& f) const {
  for (int z = origin_.z(); z < origin_.z() + n_; ++z)
    for (int y = origin_.y(); y < origin_.y() + n_; ++y)
      for (int x = origin_.x(); x < origin_.x() + n_; ++x)
        if (Occupied(Storage(x, y, z))) f(CentreOf({x, y, z}));
}

// clear every voxel whose index along `axis` is in [lo, hi] (any other index)
void LocalMap::ClearSlab(int axis, int lo, int hi) {
  const size_t cells = log_odds_.size();
  const size_t stride = size_t{1} << (axis * log2_);
  for (int i = lo; i <= hi; ++i) {
    const size_t sa = static_cast<size_t>(i & mask_) * stride;
    // walk all storage cells with this coordinate along `axis`
    for (size_t base = 0; base < cells; base += stride * n_)
      for (size_t k = 0; k < stride; ++k) log_odds_[base + sa + k] = 0.f;
  }
}

void LocalMap::Recenter(const Eigen::Vector3d& p_W) {
  const Eigen::Vector3i new_origin = IndexOf(p_W) - Eigen::Vector3i::Constant(n_ / 2);
  const Eigen::Vector3i d = new_origin - origin_;
  if (d.isZero()) return;
  if ((d.array().abs() >= n_).any()) {
    origin_ = new_origin;
    Clear();
    return;
  }
  Box dirty_new;
  const Eigen::Vector3i new_hi = new_origin + Eigen::Vector3i::Constant(n_ - 1);
  for (int a = 0; a < 3; ++a) {
    if (d[a] == 0) continue;
    // old indices that leave along this axis
    const int leave_lo = d[a] > 0 ? origin_[a] : origin_[a] + n_ + d[a];
    const int leave_hi = d[a] > 0 ? origin_[a] + d[a] - 1 : origin_[a] + n_ - 1;
    ClearSlab(a, leave_lo, leave_hi);
    // new indices that enter: fresh voxels need their field
    Box enter;
    enter.lo = new_origin;
    enter.hi = new_hi;
    enter.lo[a] = d[a] > 0 ? origin_[a] + n_ : new_origin[a];
    enter.hi[a] = d[a] > 0 ? new_hi[a] : origin_[a] - 1;
    dirty_new.Extend(enter);
    // obstacles that left may have been the nearest of voxels at the new face
    Box face;
    face.lo = new_origin;
    face.hi = new_hi;
    face.lo[a] = face.hi[a] = d[a] > 0 ? new_origin[a] : new_hi[a];
    dirty_new.Extend(face);
  }
  // keep the pending dirty box, clipped to the new window
  if (!dirty_.Empty()) {
    Box kept = dirty_;
    kept.lo = kept.lo.cwiseMax(new_origin);
    kept.hi = kept.hi.cwiseMin(new_hi);
    dirty_ = kept.Empty() ? Box() : kept;
  }
  origin_ = new_origin;
  dirty_.Extend(dirty_new);
}

void LocalMap::CastRay(const Eigen::Vector3d& s, const Eigen::Vector3i& end, bool hit) {
  // ray from s (voxel units) to the centre of voxel `end`, clipped to the map box
  const Eigen::Vector3d e = end.cast<double>().array() + 0.5;
  const Eigen::Vector3d dir = e - s;
  double t0 = 0.0, t1 = 1.0;
  for (int a = 0; a < 3; ++a) {
    const double lo = origin_[a], hi = origin_[a] + n_;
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
  const Eigen::Vector3i lo_i = origin_;
  const Eigen::Vector3i hi_i = origin_ + Eigen::Vector3i::Constant(n_ - 1);
  auto clamp_floor = [&](const Eigen::Vector3d& p) {
    Eigen::Vector3i i(FloorToInt(p.x()), FloorToInt(p.y()), FloorToInt(p.z()));
    return Eigen::Vector3i(i.cwiseMax(lo_i).cwiseMin(hi_i));
  };
  Eigen::Vector3i c = clamp_floor(s + t0 * dir);
  const bool end_inside = ContainsIndex(end);
  const Eigen::Vector3i last = end_inside ? end : clamp_floor(s + t1 * dir);

  // 3-D DDA (Amanatides-Woo), stepping only along axes that still differ from
  // `last` so it ends exactly there after |last - c|_1 steps; an axis that is
  // done has t_max = +inf, a degenerate one (dir ~ 0, left by clamping) a
  // huge finite value so it goes last
  constexpr double kDone = std::numeric_limits<double>::infinity();
  constexpr double kLate = 1e300;
  int step[3], rem[3], pos[3];
  double t_max[3], t_delta[3];
  for (int a = 0; a < 3; ++a) {
    step[a] = last[a] > c[a] ? 1 : (last[a] < c[a] ? -1 : 0);
    rem[a] = std::abs(last[a] - c[a]);
    pos[a] = c[a] & mask_;
    if (step[a] == 0) {
      t_max[a] = kDone;
      t_delta[a] = 0.0;
    } else if (std::abs(dir[a]) < 1e-12) {
      t_max[a] = kLate;
      t_delta[a] = 0.0;
    } else {
      const double boundary = c[a] + (step[a] > 0 ? 1.0 : 0.0);
      t_max[a] = std::max(0.0, (boundary - s[a]) / dir[a]);
      t_delta[a] = 1.0 / std::abs(dir[a]);
    }
  }
  const int l1 = log2_, l2 = 2 * log2_;
  uint8_t* flags = flags_.data();
  size_t st = static_cast<size_t>(pos[0]) | (static_cast<size_t>(pos[1]) << l1) | (static_cast<size_t>(pos[2]) << l2);
  int steps = rem[0] + rem[1] + rem[2];
  while (steps > 0) {
    if (flags[st] == 0) touched_.push_back(static_cast<uint32_t>(st));
    flags[st] |= 1;
    const int a = t_max[0] <= t_max[1] ? (t_max[0] <= t_max[2] ? 0 : 2) : (t_max[1] <= t_max[2] ? 1 : 2);
    pos[a] = (pos[a] + step[a]) & mask_;
    t_max[a] = --rem[a] == 0 ? kDone : t_max[a] + t_delta[a];
    st = static_cast<size_t>(pos[0]) | (static_cast<size_t>(pos[1]) << l1) | (static_cast<size_t>(pos[2]) << l2);
    --steps;
  }
  if (flags[st] == 0) touched_.push_back(static_cast<uint32_t>(st));
  flags[st] |= (end_inside && hit) ? 2 : 1;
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

  // depth -> points -> endpoint voxels (one per voxel; a hit wins over free-only)
  const Eigen::Matrix3d R_WC = T_WC.linear();
  const Eigen::Vector3d p_WC = T_WC.translation();
  const double inv_res = 1.0 / params_.resolution_m;
  const double min_r2 = params_.min_range_m * params_.min_range_m;
  const double max_r2 = params_.max_range_m * params_.max_range_m;
  constexpr size_t kNoSlot = ~size_t{0};
  uint64_t last_key = 0;
  size_t last_slot = kNoSlot;
  for (int v = 0; v < K.height; ++v) {
    const float* row = depth.depth_m.data() + static_cast<size_t>(v) * K.width;
    for (int u = 0; u < K.width; ++u) {
      const double dep = row[u];
      if (!(dep > 0.0) || !std::isfinite(dep)) continue;
      // pixel centres at (u + 0.5, v + 0.5): the image origin is the top-left pixel's corner
      Eigen::Vector3d p_C = K.BackProject(u + 0.5, v + 0.5, dep);
      const double r2 = p_C.squaredNorm();
      if (r2 < min_r2) continue;
      bool hit = true;
      if (r2 > max_r2) {
        p_C *= params_.max_range_m / std::sqrt(r2);
        hit = false;
      }
      const Eigen::Vector3d p_W = R_WC * p_C + p_WC;
      if (hit) {
        bool excluded = false;
        for (const auto& box : exclusion_W)
          if (box.contains(p_W)) {
            excluded = true;
            break;
          }
        if (excluded) continue;
      }
      const Eigen::Vector3i idx(FloorToInt(p_W.x() * inv_res), FloorToInt(p_W.y() * inv_res),
                                FloorToInt(p_W.z() * inv_res));
      const uint64_t key = PackKey(idx);
      // neighbouring pixels mostly share the previous pixel's voxel
      if (key != last_key || last_slot == kNoSlot) {
        last_key = key;
        last_slot = EndpointSlot(key);
      }
      const size_t slot = last_slot;
      hash_hit_[slot] |= hit ? 1 : 0;
    }
  }

  // cast one ray per endpoint voxel, flagging free / hit voxels
  touched_.clear();
  const Eigen::Vector3d s_vox = p_WC * inv_res;
  for (const uint32_t slot : endpoints_) CastRay(s_vox, UnpackKey(hash_keys_[slot]), hash_hit_[slot] != 0);

  // apply one log-odds update per touched voxel (hit wins over free)
  const float hit_lo = static_cast<float>(params_.log_odds_hit);
  const float miss_lo = static_cast<float>(params_.log_odds_miss);
  const float lo_min = static_cast<float>(params_.log_odds_min);
  const float lo_max = static_cast<float>(params_.log_odds_max);
  for (const uint32_t st : touched_) {
    const bool was = Occupied(st);
    float& l = log_odds_[st];
    l = (flags_[st] & 2) ? std::min(l + hit_lo, lo_max) : std::max(l + miss_lo, lo_min);
    flags_[st] = 0;
    if (Occupied(st) != was) dirty_.Extend(IndexOfStorage(st));
  }

  // voxels inside the pedestrians' boxes are set free (Sec. III-E)
  const Eigen::Vector3i win_hi = origin_ + Eigen::Vector3i::Constant(n_ - 1);
  for (const auto& box : exclusion_W) {
    if (box.isEmpty()) continue;
    // voxels whose centre lies in the box
    Eigen::Vector3i lo, hi;
    for (int a = 0; a < 3; ++a) {
      lo[a] = static_cast<int>(std::ceil(box.min()[a] * inv_res - 0.5));
      hi[a] = FloorToInt(box.max()[a] * inv_res - 0.5);
    }
    lo = lo.cwiseMax(origin_);
    hi = hi.cwiseMin(win_hi);
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const size_t st = Storage(x, y, z);
          const bool was = Occupied(st);
          log_odds_[st] = std::min(log_odds_[st], miss_lo);
          if (was) dirty_.Extend(Eigen::Vector3i(x, y, z));
        }
  }
}

// 1-D lower envelope of parabolas (Felzenszwalb-Huttenlocher), over
// row_f_[0, n), entries >= the truncation skipped; writes squared distances
// for positions [out_lo, out_hi] into out[0..], +inf at or beyond truncation
void LocalMap::EnvelopePass(int n, int out_lo, int out_hi, float* out) {
  const float* f = row_f_.data();
  int* v = env_v_.data();
  float* z = env_z_.data();
  int k = -1;
  for (int q = 0; q < n; ++q) {
    const float fq = f[q];
    if (!(fq < trunc2_vox_)) continue;
    const float hq = fq + static_cast<float>(q * q);
    if (k < 0) {
      k = 0;
      v[0] = q;
      z[0] = -kInf;
      z[1] = kInf;
      continue;
    }
    float sct;
    while (true) {
      const int vk = v[k];
      sct = (hq - (f[vk] + static_cast<float>(vk * vk))) / static_cast<float>(2 * (q - vk));
      if (sct <= z[k]) {
        --k;  // z[0] = -inf stops this at k = 0
      } else {
        break;
      }
    }
    ++k;
    v[k] = q;
    z[k] = sct;
    z[k + 1] = kInf;
  }
  if (k < 0) {
    std::fill(out, out + (out_hi - out_lo + 1), kInf);
    return;
  }
  int j = 0;
  for (int p = out_lo; p <= out_hi; ++p) {
    const float pf = static_cast<float>(p);
    while (z[j + 1] < pf) ++j;
    const float dp = static_cast<float>(p - v[j]);
    const float val = dp * dp + f[v[j]];
    out[p - out_lo] = val < trunc2_vox_ ? val : kInf;
  }
}

// separable exact EDF over the output box r: a binary pass along z (rows of x
// processed together, so memory is walked contiguously), then lower-envelope
// passes along y and x; inputs reach trunc_vox_ beyond r (farther ones cannot
// be nearer than the truncation)
void LocalMap::UpdateBox(const Box& r) {
  const Eigen::Vector3i win_lo = origin_;
  const Eigen::Vector3i win_hi = origin_ + Eigen::Vector3i::Constant(n_ - 1);
  const Eigen::Vector3i g = Eigen::Vector3i::Constant(trunc_vox_);
  const Eigen::Vector3i plo = (r.lo - g).cwiseMax(win_lo);
  const Eigen::Vector3i phi = (r.hi + g).cwiseMin(win_hi);
  const size_t sy = size_t{1} << log2_;
  const size_t sz = size_t{1} << (2 * log2_);
  const int big = 4 * n_ + 4;
  auto sx_of = [&](int x) { return static_cast<size_t>(x & mask_); };
  auto sy_of = [&](int y) { return static_cast<size_t>(y & mask_) * sy; };
  auto sz_of = [&](int z) { return static_cast<size_t>(z & mask_) * sz; };

  // storage offsets of the input reach along each axis
  int* xoff = off_x_.data();
  int* yoff = off_y_.data();
  for (int x = plo.x(); x <= phi.x(); ++x) xoff[x - plo.x()] = static_cast<int>(sx_of(x));
  for (int y = plo.y(); y <= phi.y(); ++y) yoff[y - plo.y()] = static_cast<int>(sy_of(y));
  // the x reach as at most two contiguous storage runs [run_lo, run_hi)
  int runs[2][3];  // storage start, storage end, offset into the reach
  int nruns = 0;
  {
    const int s0 = static_cast<int>(sx_of(plo.x()));
    const int len = phi.x() - plo.x() + 1;
    const int first = std::min(len, n_ - s0);
    runs[nruns][0] = s0;
    runs[nruns][1] = s0 + first;
    runs[nruns++][2] = 0;
    if (first < len) {
      runs[nruns][0] = 0;
      runs[nruns][1] = len - first;
      runs[nruns++][2] = first;
    }
  }

  // pass z on the binary occupancy, for (x, y) in the input reach, z in r:
  // distance to the nearest occupied voxel along z (forward, then backward),
  // rows of x processed together so memory is walked contiguously
  float* near = row_near_.data();  // (N) per x: last / next occupied z
  const float thr = threshold_;
  const float fbig = static_cast<float>(big);
  const float t2 = trunc2_vox_;
  for (int y = plo.y(); y <= phi.y(); ++y) {
    const size_t by = sy_of(y);
    std::fill(near, near + (phi.x() - plo.x() + 1), -fbig);
    for (int z = plo.z(); z <= phi.z(); ++z) {
      const size_t b = by | sz_of(z);
      const bool out = z >= r.lo.z() && z <= r.hi.z();
      const float zf = static_cast<float>(z - plo.z());
      for (int k = 0; k < nruns; ++k) {
        const float* lo = log_odds_.data() + b + runs[k][0];
        float* dst = tmp2_.data() + b + runs[k][0];
        float* nr = near + runs[k][2];
        const int len = runs[k][1] - runs[k][0];
        for (int j = 0; j < len; ++j) nr[j] = lo[j] > thr ? zf : nr[j];
        if (out)
          for (int j = 0; j < len; ++j) dst[j] = zf - nr[j];  // forward distance
      }
    }
    std::fill(near, near + (phi.x() - plo.x() + 1), fbig);
    for (int z = phi.z(); z >= plo.z(); --z) {
      const size_t b = by | sz_of(z);
      const bool out = z >= r.lo.z() && z <= r.hi.z();
      const float zf = static_cast<float>(z - plo.z());
      for (int k = 0; k < nruns; ++k) {
        const float* lo = log_odds_.data() + b + runs[k][0];
        float* dst = tmp2_.data() + b + runs[k][0];
        float* nr = near + runs[k][2];
        const int len = runs[k][1] - runs[k][0];
        for (int j = 0; j < len; ++j) nr[j] = lo[j] > thr ? zf : nr[j];
        if (out)
          for (int j = 0; j < len; ++j) {
            const float d = std::min(dst[j], nr[j] - zf);
            const float d2 = d * d;
            dst[j] = d2 < t2 ? d2 : kInf;
          }
      }
    }
  }

  // pass y (in place in tmp2_), for x in the input reach, z in r
  const int ny = phi.y() - plo.y() + 1;
  for (int z = r.lo.z(); z <= r.hi.z(); ++z)
    for (int x = plo.x(); x <= phi.x(); ++x) {
      const size_t base = sx_of(x) | sz_of(z);
      bool any = false;
      for (int j = 0; j < ny; ++j) {
        const float fv = tmp2_[base + yoff[j]];
        row_f_[j] = fv;
        any |= fv < trunc2_vox_;
      }
      if (!any) {
        for (int y = r.lo.y(); y <= r.hi.y(); ++y) tmp2_[base + yoff[y - plo.y()]] = kInf;
        continue;
      }
      EnvelopePass(ny, r.lo.y() - plo.y(), r.hi.y() - plo.y(), row_out_.data());
      for (int y = r.lo.y(); y <= r.hi.y(); ++y) tmp2_[base + yoff[y - plo.y()]] = row_out_[y - r.lo.y()];
    }

  // pass x into the field, for (y, z) in r
  const int nx = phi.x() - plo.x() + 1;
  for (int z = r.lo.z(); z <= r.hi.z(); ++z)
    for (int y = r.lo.y(); y <= r.hi.y(); ++y) {
      const size_t base = sy_of(y) | sz_of(z);
      bool any = false;
      for (int j = 0; j < nx; ++j) {
        const float fv = tmp2_[base + xoff[j]];
        row_f_[j] = fv;
        any |= fv < trunc2_vox_;
      }
      if (!any) {
        for (int x = r.lo.x(); x <= r.hi.x(); ++x) edt2_[base + xoff[x - plo.x()]] = kInf;
        continue;
      }
      EnvelopePass(nx, r.lo.x() - plo.x(), r.hi.x() - plo.x(), row_out_.data());
      for (int x = r.lo.x(); x <= r.hi.x(); ++x) edt2_[base + xoff[x - plo.x()]] = row_out_[x - r.lo.x()];
    }
}

void LocalMap::UpdateDistanceField() {
  if (dirty_.Empty()) return;
  Box r;
  const Eigen::Vector3i g = Eigen::Vector3i::Constant(trunc_vox_);
  r.lo = (dirty_.lo - g).cwiseMax(origin_);
  r.hi = (dirty_.hi + g).cwiseMin(origin_ + Eigen::Vector3i::Constant(n_ - 1));
  dirty_ = Box();
  if (!r.Empty()) UpdateBox(r);
}

void LocalMap::RecomputeDistanceField() {
  Box r;
  r.lo = origin_;
  r.hi = origin_ + Eigen::Vector3i::Constant(n_ - 1);
  dirty_ = Box();
  UpdateBox(r);
}

std::vector<Eigen::AlignedBox3d> ExclusionBoxes(const std::vector<ObstaclePrediction>& obstacles, double t,
                                                const MapParams& params) {
  std::vector<Eigen::AlignedBox3d> boxes;
  boxes.reserve(obstacles.size());
  const Eigen::Vector3d half = 0.5 * params.clear_box_m;
  for (const auto& o : obstacles) {
    const Eigen::Vector3d c = o.CentreAt(t);
    boxes.emplace_back(c - half, c + half);
  }
  return boxes;
}

}  // namespace asaa::core
