#pragma once
// The end voxels of one depth frame, each listed once with whether a hit
// ended in it (LocalMap::InsertDepth casts one ray per end voxel): a bit set
// over the cube of voxels within max range of the camera, listed in the
// order first seen, and an open-addressing hash for any outside the cube (or
// for all, when the cube would be too large).

#include <cstddef>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace asaa::core {

/// End voxel key: a voxel index in 21 bits per axis (offset so negative
/// indices pack), bit 63 (kEndHitBit) set for a hit.
constexpr uint64_t kEndHitBit = uint64_t{1} << 63;
/// No end voxel (a dropped pixel).
constexpr uint64_t kNoEndKey = ~uint64_t{0};

/// The key of voxel index i, without the hit bit.
inline uint64_t PackEndKey(const Eigen::Vector3i& i) {
  constexpr int64_t kOff = 1 << 20;
  constexpr uint64_t kM = (uint64_t{1} << 21) - 1;
  return (static_cast<uint64_t>(i.x() + kOff) & kM) | ((static_cast<uint64_t>(i.y() + kOff) & kM) << 21) |
         ((static_cast<uint64_t>(i.z() + kOff) & kM) << 42);
}

/// The voxel index of key k (without the hit bit).
inline Eigen::Vector3i UnpackEndKey(uint64_t k) {
  constexpr int kOff = 1 << 20;
  constexpr uint64_t kM = (uint64_t{1} << 21) - 1;
  return {static_cast<int>(k & kM) - kOff, static_cast<int>((k >> 21) & kM) - kOff,
          static_cast<int>((k >> 42) & kM) - kOff};
}

/// The set of one frame's end voxels; scratch reused between frames.
class EndVoxelSet {
 public:
  /// For rays up to max_range_m (m) in voxels of resolution_m (m).
  EndVoxelSet(double max_range_m, double resolution_m);

  /// Empties the set for a frame of at most max_points points taken from the
  /// camera voxel cam_i (the cube is centred on it).
  void BeginFrame(const Eigen::Vector3i& cam_i, size_t max_points);
  /// Adds keys[0, n) in order; kNoEndKey is skipped, a hit wins over free.
  void InsertKeys(const uint64_t* keys, int n);
  /// Distinct end voxels so far, in the cube and in the hash.
  [[nodiscard]] size_t Size() const { return n_cube_ + endpoints_.size(); }

  /// Calls f(end, hit) with each end voxel index end and whether a hit ended
  /// in it: the cube's in the order first seen, then the hash's; the cube's
  /// bits are cleared for the next frame.
  template <typename F>
  void Drain(F&& f) {
    const unsigned side = static_cast<unsigned>(side_);
    uint64_t* end_bits = end_bits_.data();
    uint64_t* hit_bits = end_hit_bits_.data();
    const uint32_t* ends = ends_.data();
    for (size_t j = 0; j < n_cube_; ++j) {
      const Eigen::Vector3i ce(static_cast<int>(ends[j] & 255), static_cast<int>((ends[j] >> 8) & 255),
                               static_cast<int>(ends[j] >> 16));
      const uint32_t e = static_cast<uint32_t>(ce.x()) +
                         side * (static_cast<uint32_t>(ce.y()) + side * static_cast<uint32_t>(ce.z()));
      const Eigen::Vector3i end = lo_ + ce;
      const uint64_t bit = uint64_t{1} << (e & 63);
      f(end, (hit_bits[e >> 6] & bit) != 0);
      end_bits[e >> 6] &= ~bit;
      hit_bits[e >> 6] &= ~bit;
    }
    for (const uint32_t slot : endpoints_) f(UnpackEndKey(hash_keys_[slot]), hash_hit_[slot] != 0);
  }

 private:
  size_t Slot(uint64_t key);
  void GrowHash();

  // the cube: side^3 bits, at most 2^24 (side <= 256, a coordinate in 8 bits)
  int side_ = 0;                                   // side of the cube around the camera voxel (voxels), 0: none
  Eigen::Vector3i lo_ = Eigen::Vector3i::Zero();   // its lowest index this frame
  std::vector<uint64_t> end_bits_, end_hit_bits_;  // (side^3 bits) end voxel seen, with a hit
  std::vector<uint32_t> ends_;  // (min(points, side^3 + 1)) cube coordinates (8 bits each, x lowest)
                                // of the end voxels in the order first seen
  size_t n_cube_ = 0;           // end voxels listed in ends_
  // the hash, of the end voxels outside the cube
  std::vector<uint64_t> hash_keys_;   // keys (without the hit bit)
  std::vector<uint32_t> hash_stamp_;  // generation of each slot
  std::vector<uint8_t> hash_hit_;     // end voxel has a hit
  uint32_t hash_gen_ = 0;             // this frame's generation
  std::vector<uint32_t> endpoints_;   // slots in insertion order
};

}  // namespace asaa::core
