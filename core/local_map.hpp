#pragma once
// Egocentric local occupancy map (ewok-style ring buffer, the paper's ref.
// Ringbuffer) with its truncated Euclidean distance field (Sec. III-E).
//
// Index conventions: voxel index i = floor(p / res) per axis; the map covers
// the index box [origin, origin + N) with N = 2^size_log2; a voxel is stored
// at (i & (N - 1)) per axis, x fastest, so recentring moves no memory.
// Occupancy is a clamped log-odds per voxel (0 = unknown, > threshold =
// occupied). The distance field holds, per voxel, the squared distance (in
// voxels^2) from its centre to the nearest occupied voxel centre, exact
// (a binary pass along z, then Felzenszwalb-Huttenlocher lower envelopes
// along y and x), truncated, recomputed over the changed region only.

#include <cstdint>
#include <functional>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/obstacle.hpp"
#include "core/serialize.hpp"
#include "core/static_distance.hpp"

namespace asaa::core {

/// Parameters of the local map (defaults: DESIGN "Numbers to start from").
struct MapParams {
  int size_log2 = 6;              // voxels per axis = 2^size_log2 (-)
  double resolution_m = 0.12;     // voxel edge (m)
  double truncation_m = 0.8;      // distance field cap (m)
  double max_range_m = 5.0;       // rays longer than this mark free space only up to it (m)
  double min_range_m = 0.2;       // points closer than this are ignored (m)
  double log_odds_hit = 0.85;     // added at a ray's end voxel (-)
  double log_odds_miss = -0.4;    // added along a ray (-)
  double log_odds_min = -2.0;     // clamp (-)
  double log_odds_max = 3.5;      // clamp (-)
  double occupied_threshold = 0.0;  // log-odds above this: occupied (-)
  Eigen::Vector3d clear_box_m{0.6, 0.6, 2.4};  // box cleared around each tracked pedestrian (m)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("size_log2", &size_log2, Check().In(2, 9));
    a->Visit("resolution_m", &resolution_m, Check().Positive());
    a->Visit("truncation_m", &truncation_m, Check().Positive());
    a->Visit("max_range_m", &max_range_m, Check().Positive());
    a->Visit("min_range_m", &min_range_m, Check().NonNegative());
    a->Visit("log_odds_hit", &log_odds_hit, Check().Positive());
    a->Visit("log_odds_miss", &log_odds_miss, Check().Below(0.0));
    a->Visit("log_odds_min", &log_odds_min, Check().Below(0.0));
    a->Visit("log_odds_max", &log_odds_max, Check().Positive());
    a->Visit("occupied_threshold", &occupied_threshold, Check());
    a->Visit("clear_box_m", &clear_box_m, Check().NonNegative());
  }
};

/// Ring-buffer voxel map plus truncated EDF; a copyable value type.
class LocalMap : public StaticDistance {
 public:
  /// Throws std::invalid_argument on inconsistent parameters.
  explicit LocalMap(const MapParams& params);

  /// Shift the origin (whole voxels) so p_W lies in the centre voxel block;
  /// voxels leaving the box are cleared (unknown), nothing moves in memory.
  void Recenter(const Eigen::Vector3d& p_W);

  /// Insert one depth frame taken from camera pose T_WC (C: FLU, x optical).
  /// Points are voxel-downsampled, one ray per end voxel; rays beyond
  /// max_range mark free space only; points inside any exclusion box are
  /// dropped and the voxels inside the boxes are set free (Sec. III-E).
  void InsertDepth(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                   const std::vector<Eigen::AlignedBox3d>& exclusion_W);

  /// Recompute the distance field over the region changed since the last
  /// call (grown by the truncation distance).
  void UpdateDistanceField();
  /// Recompute the distance field over the whole map.
  void RecomputeDistanceField();

  /// Truncated distance (m) to the nearest occupied voxel centre, of the
  /// voxel containing p_W; false outside the map (then *d is untouched).
  [[nodiscard]] bool Distance(const Eigen::Vector3d& p_W, double* d) const override;
  /// Distance as above plus its gradient (central differences of the voxel
  /// values, one-sided at the map border; zero where the field is flat).
  [[nodiscard]] bool DistanceGradient(const Eigen::Vector3d& p_W, double* d, Eigen::Vector3d* grad) const;
  /// True when p_W is inside the map and its voxel is occupied.
  [[nodiscard]] bool IsOccupied(const Eigen::Vector3d& p_W) const;
  /// True when p_W lies in the map's box.
  [[nodiscard]] bool Contains(const Eigen::Vector3d& p_W) const;
  /// Direct write (log-odds to max or min); ignored outside the map.
  void SetOccupied(const Eigen::Vector3d& p_W, bool occupied);
  /// Forget everything (origin kept).
  void Clear();

  /// Index of the lowest-corner voxel.
  [[nodiscard]] Eigen::Vector3i OriginIndex() const { return origin_; }
  /// Voxels per axis.
  [[nodiscard]] int Size() const { return n_; }
  /// Voxel edge (m).
  [[nodiscard]] double Resolution() const { return params_.resolution_m; }
  [[nodiscard]] const MapParams& Params() const { return params_; }
  /// Voxel index containing p_W.
  [[nodiscard]] Eigen::Vector3i IndexOf(const Eigen::Vector3d& p_W) const;
  /// Centre of voxel index i (m).
  [[nodiscard]] Eigen::Vector3d CentreOf(const Eigen::Vector3i& i) const;
  /// True when voxel index i is inside the map.
  [[nodiscard]] bool ContainsIndex(const Eigen::Vector3i& i) const;
  /// Log-odds of voxel index i (must be inside).
  [[nodiscard]] float LogOdds(const Eigen::Vector3i& i) const;
  /// Squared distance (voxels^2) of voxel index i (must be inside); +inf
  /// where the truncated distance is reached.
  [[nodiscard]] float SquaredDistanceVoxels(const Eigen::Vector3i& i) const;
  /// Calls f with the centre of every occupied voxel (index order, x fastest).
  void ForEachOccupied(const std::function<void(const Eigen::Vector3d& centre_W)>& f) const;

 private:
  struct Box {  // inclusive index box; empty when lo > hi on any axis
    Eigen::Vector3i lo{1, 1, 1};
    Eigen::Vector3i hi{0, 0, 0};
    [[nodiscard]] bool Empty() const { return (lo.array() > hi.array()).any(); }
    void Extend(const Eigen::Vector3i& i);
    void Extend(const Box& b);
  };

  [[nodiscard]] size_t Storage(int ix, int iy, int iz) const {
    return static_cast<size_t>(ix & mask_) | (static_cast<size_t>(iy & mask_) << log2_) |
           (static_cast<size_t>(iz & mask_) << (2 * log2_));
  }
  [[nodiscard]] size_t Storage(const Eigen::Vector3i& i) const { return Storage(i.x(), i.y(), i.z()); }
  [[nodiscard]] Eigen::Vector3i IndexOfStorage(size_t s) const;
  [[nodiscard]] bool Occupied(size_t s) const { return log_odds_[s] > threshold_; }
  [[nodiscard]] double DistanceAt(size_t s) const;
  void ClearSlab(int axis, int lo, int hi);
  void CastRay(const Eigen::Vector3d& s_vox, const Eigen::Vector3i& end, bool hit);
  void UpdateBox(const Box& region);
  void EnvelopePass(int n, int out_lo, int out_hi, float* out);
  size_t EndpointSlot(uint64_t key);
  void GrowEndpointHash();

  // parameters and derived constants
  MapParams params_;
  int log2_ = 6;
  int n_ = 64;
  int mask_ = 63;
  int trunc_vox_ = 7;        // ceil(truncation / res): reach of the field (voxels)
  float trunc2_vox_ = 44.f;  // (truncation / res)^2 (voxels^2)
  float threshold_ = 0.f;

  // state
  Eigen::Vector3i origin_ = Eigen::Vector3i::Zero();
  std::vector<float> log_odds_;  // (N^3), storage order
  std::vector<float> edt2_;      // (N^3), squared distance (voxels^2), +inf beyond truncation
  Box dirty_;                    // index box whose occupancy changed since the last update

  // scratch, reused between calls
  std::vector<float> tmp2_;        // (N^3) intermediate of the separable passes
  std::vector<uint8_t> flags_;     // (N^3) per-frame ray flags: 1 free, 2 hit
  std::vector<uint32_t> touched_;  // storage indices with flags set
  std::vector<uint64_t> hash_keys_;   // endpoint voxel dedupe (open addressing)
  std::vector<uint32_t> hash_stamp_;  // generation of each slot
  std::vector<uint8_t> hash_hit_;     // endpoint has a hit
  uint32_t hash_gen_ = 0;
  std::vector<uint32_t> endpoints_;  // slots in insertion order
  std::vector<float> row_f_;         // (N) one row of the input
  std::vector<float> row_out_;       // (N)
  std::vector<int> env_v_;           // (N) envelope parabola apexes
  std::vector<float> env_z_;         // (N + 1) envelope breakpoints
  std::vector<float> row_near_;      // (N) last / next occupied z per x
  std::vector<int> off_x_, off_y_;   // (N) storage offsets along x, y
};

/// Boxes of size params.clear_box_m centred on each tracked obstacle's
/// predicted centre at time t (s), for LocalMap::InsertDepth (Sec. III-E).
[[nodiscard]] std::vector<Eigen::AlignedBox3d> ExclusionBoxes(const std::vector<ObstaclePrediction>& obstacles,
                                                              double t, const MapParams& params);

}  // namespace asaa::core
