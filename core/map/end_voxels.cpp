#include "core/map/end_voxels.hpp"

#include <algorithm>
#include <cmath>

namespace asaa::core {

namespace {

uint64_t HashKey(uint64_t k) {  // splitmix64 finaliser
  k ^= k >> 30;
  k *= 0xbf58476d1ce4e5b9ULL;
  k ^= k >> 27;
  k *= 0x94d049bb133111ebULL;
  k ^= k >> 31;
  return k;
}

}  // namespace

EndVoxelSet::EndVoxelSet(double max_range_m, double resolution_m) {
  // the cube of possible end voxels around the camera voxel (side^3 bits, at
  // most 2^24: side <= 256, a coordinate in 8 bits)
  const int reach_end = static_cast<int>(std::ceil(max_range_m / resolution_m)) + 2;
  side_ = 2 * reach_end + 1;
  if (static_cast<double>(side_) * side_ * side_ > static_cast<double>(1 << 24)) side_ = 0;
  const size_t end_words = (static_cast<size_t>(side_) * side_ * side_ + 63) / 64;
  end_bits_.assign(end_words, 0);
  end_hit_bits_.assign(end_words, 0);
}

void EndVoxelSet::BeginFrame(const Eigen::Vector3i& cam_i, size_t max_points) {
  // a new generation empties the hash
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
  // the cube around the camera voxel (its bits were cleared by Drain), with
  // room for every distinct end voxel plus the slot a repeated one is written to
  lo_ = cam_i - Eigen::Vector3i::Constant(side_ / 2);
  const size_t side = static_cast<size_t>(side_);
  const size_t cap = std::min(max_points, side * side * side + 1);
  if (ends_.size() < cap) ends_.resize(cap);
  n_cube_ = 0;
}

// in the cube branch free: a repeated key sets the bits it has set, and is
// listed past the end of the list; a key equal to the one before changes
// nothing and is skipped
void EndVoxelSet::InsertKeys(const uint64_t* keys, int n) {
  const unsigned side = static_cast<unsigned>(side_);
  uint64_t* end_bits = end_bits_.data();
  uint64_t* hit_bits = end_hit_bits_.data();
  uint32_t* ends = ends_.data();
  size_t n_ends = n_cube_;
  uint64_t last = kNoEndKey;
  for (int j = 0; j < n; ++j) {
    const uint64_t key = keys[j];
    if (key == last) continue;
    last = key;
    if (key == kNoEndKey) continue;
    const uint64_t k = key & ~kEndHitBit;
    const Eigen::Vector3i c = UnpackEndKey(k) - lo_;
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
      const size_t slot = Slot(k);
      if (key & kEndHitBit) hash_hit_[slot] = 1;
    }
  }
  n_cube_ = n_ends;
}

// slot of key in the hash, inserted (and listed) when new
size_t EndVoxelSet::Slot(uint64_t key) {
  if (2 * (endpoints_.size() + 1) > hash_keys_.size()) GrowHash();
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

// double the hash, keeping this generation's entries in their order
void EndVoxelSet::GrowHash() {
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

}  // namespace asaa::core
