#pragma once
// Egocentric local occupancy map (ewok-style ring buffer, the paper's ref.
// Ringbuffer, see core/map/voxel_window.hpp) with its truncated Euclidean distance
// field (Sec. III-E, core/map/distance_field.hpp), brought up to date from
// the occupancy changes when it is read (or at UpdateDistanceField).
// Occupancy is a clamped log-odds per voxel (0 = unknown, > threshold =
// occupied).

#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/map/backprojection.hpp"
#include "core/map/distance_field.hpp"
#include "core/map/end_voxels.hpp"
#include "core/map/projective_free.hpp"
#include "core/map/ray_walk.hpp"
#include "core/messages.hpp"
#include "core/obstacle.hpp"
#include "core/serialize.hpp"
#include "core/static_distance.hpp"
#include "core/map/voxel_window.hpp"

namespace asaa::core {

/// How a frame's free space is found (MapParams::free_space).
enum class FreeSpace { kRays, kProjective };
constexpr std::array<const char*, 2> EnumNames(FreeSpace) { return {"rays", "projective"}; }

/// Parameters of the local map (defaults: the authors' values, FIDELITY.md rows 34-36).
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
  // log-odds above this: occupied. At log_odds_hit (default) a voxel never
  // seen needs two hits, as the authors' isOccupied (d > hit); 0: one hit (-)
  double occupied_threshold = 0.85;
  // log-odds below this: observed free (the planner's unknown_space rule). At
  // log_odds_miss (default) a voxel needs a net two misses, as the authors'
  // isFree (d < miss); 0 is unknown (-)
  double free_threshold = -0.4;
  Eigen::Vector3d clear_box_m{0.6, 0.6, 2.4};  // box cleared around each detected pedestrian (m)
  // a track gets a box only if its last detection was captured at most this
  // long before the frame being inserted: the newest detection frame (15 Hz,
  // delivered 0.18 s after capture), not tracks seen earlier (s)
  double clear_box_max_age_s = 0.25;
  // Pixels back-projected on a grid of this step; a pixel between two grid
  // pixels whose end voxels agree is taken to share it (exact on a planar
  // surface), any other is back-projected. At 2 (320 px over 80 deg: 190.7 px
  // focal length) grid pixels are 5.2 cm apart at 5 m, under half a 0.12 m
  // voxel, so clean street frames give the end voxels of stride 1 but for
  // features thinner than the stride (< 0.01% of voxels differ) with ~45%
  // fewer pixels back-projected; on noisy stereo depth it drops single-pixel
  // outliers (~2% of occupied voxels, 99% of them next to a kept one) (-)
  int pixel_stride = 2;
  // Within this distance of the camera a ray (walked from its end) stops at
  // the first voxel already freed this frame, where hundreds of rays cross
  // the same voxels; 0: every ray runs to the camera (exact). At 1 m a street
  // frame frees ~0.4% fewer voxels than exact and a flight's map ~0.02%,
  // occupancy unchanged (bounds in local_map_test), for ~20% fewer steps (m)
  double ray_merge_range_m = 1.0;
  // The voxels a ray frees: "dda", every voxel the segment from the camera
  // to the end voxel's centre crosses (Amanatides-Woo); "bresenham", one per
  // step of the axis along which the ray is longest, an integer line from the
  // end voxel to the camera's voxel (the authors' ewok insertFreeBresenham3D;
  // a street frame frees 2% fewer voxels, the map is 10-17% faster; FIDELITY row 36)
  RayWalk ray_walk = RayWalk::kDda;
  // How a frame's free space is found: "rays", a ray walked from each end
  // voxel to the camera (ray_walk, ray_merge_range_m; the authors' ray
  // casting); "projective", no rays: every voxel of the window inside the
  // view frustum and within max_range_m is projected into the image once and
  // freed when its centre's optical depth lies before every surface of its
  // pixel_stride block by half a voxel diagonal (the end voxels and their
  // hits as with rays; core/map/projective_free.hpp). On a 6 s street flight
  // projective frees ~11% fewer voxels, none that rays holds occupied
  // (Jaccard 0.89 each; free_space_test), the map ~20% faster a frame; over
  // the paper protocol its robots fly slower and hover more (FIDELITY row
  // 60), so rays stays the default
  FreeSpace free_space = FreeSpace::kRays;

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
    a->Visit("free_threshold", &free_threshold, Check());
    a->Visit("clear_box_m", &clear_box_m, Check().NonNegative());
    a->Visit("clear_box_max_age_s", &clear_box_max_age_s, Check().NonNegative());
    a->Visit("pixel_stride", &pixel_stride, Check().In(1, 16));
    a->Visit("ray_merge_range_m", &ray_merge_range_m, Check().NonNegative());
    a->Visit("ray_walk", &ray_walk);
    a->Visit("free_space", &free_space);
    a->Order("min_range_m", min_range_m, "max_range_m", max_range_m);
    a->Order("log_odds_min", log_odds_min, "free_threshold", free_threshold);
    a->Order("free_threshold", free_threshold, "occupied_threshold", occupied_threshold, true);
    a->Order("occupied_threshold", occupied_threshold, "log_odds_max", log_odds_max);
  }
};

/// The occupied voxels of a map at one moment, one bit per voxel (storage
/// order), for looking back at what the map held (meters, videos).
struct OccupancyBits {
  Eigen::Vector3i origin = Eigen::Vector3i::Zero();  // index of the lowest-corner voxel
  int size_log2 = 0;                                 // voxels per axis = 2^size_log2
  double resolution_m = 0.0;                         // voxel edge (m)
  std::vector<uint64_t> bits;                        // (N^3 / 64), bit Storage(i) set: occupied
  /// True when an occupied voxel lies within radius_vox voxels (per axis) of p_W's voxel.
  [[nodiscard]] bool NearOccupied(const Eigen::Vector3d& p_W, int radius_vox) const;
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
  /// Points (see pixel_stride) are voxel-downsampled, one ray per end voxel,
  /// from its centre to the camera (see ray_merge_range_m): each voxel it
  /// crosses gets one miss per frame, the end voxel one hit instead (a hit
  /// wins); rays beyond max_range mark free space only; points inside any
  /// exclusion box are dropped and the voxels inside the boxes are set free
  /// (Sec. III-E). With free_space "projective" the misses are those of
  /// ProjectiveFree instead of the rays'. Deterministic: the same calls give
  /// a bit-identical map.
  void InsertDepth(const DepthImage& depth, const Eigen::Isometry3d& T_WC,
                   const std::vector<Eigen::AlignedBox3d>& exclusion_W);
  /// End voxels (hits and free-only, in the cube and in the hash) of the
  /// last InsertDepth: the rays' ends, or with free_space "projective" the
  /// voxels its hits were taken from (the same set).
  [[nodiscard]] std::size_t LastInsertedEnds() const { return last_inserted_ends_; }
  /// Voxels the last InsertDepth projected (free_space "projective"; 0 with rays).
  [[nodiscard]] std::size_t LastProjectedVoxels() const { return last_projected_voxels_; }

  /// Bring the distance field up to date with the occupancy changes since the
  /// last call (see the file comment). Reading the field does it too when
  /// changes are pending (the same field: it equals a full recomputation), so
  /// a caller may take the cost where it chooses; one thread at a time.
  void UpdateDistanceField() const;
  /// Occupancy changes wait for the distance field (the next read or update does them).
  [[nodiscard]] bool DistanceFieldPending() const { return field_.Pending(); }
  /// Recompute the distance field over the whole map.
  void RecomputeDistanceField();
  /// Tests: the plain code where the CPU has AVX2 kernels for the rays'
  /// set-up and first pass and for the log-odds update (the same map bit for bit).
  void SetScalarKernels(bool on) {
    ray_scratch_.scalar = on;
    scalar_update_ = on;
  }

  /// Truncated distance (m) to the nearest occupied voxel centre, of the
  /// voxel containing p_W; false outside the map (then *d is untouched).
  [[nodiscard]] bool Distance(const Eigen::Vector3d& p_W, double* d) const override;
  /// Distance as above plus its gradient (central differences of the voxel
  /// values, one-sided at the map border; zero where the field is flat).
  [[nodiscard]] bool DistanceGradient(const Eigen::Vector3d& p_W, double* d, Eigen::Vector3d* grad) const;
  /// True when p_W is inside the map and its voxel's log-odds is below free_threshold.
  [[nodiscard]] bool ObservedFree(const Eigen::Vector3d& p_W) const override;
  /// True when p_W is inside the map and its voxel is occupied.
  [[nodiscard]] bool IsOccupied(const Eigen::Vector3d& p_W) const;
  /// True when p_W lies in the map's box.
  [[nodiscard]] bool Contains(const Eigen::Vector3d& p_W) const;
  /// Direct write (log-odds to max or min); ignored outside the map.
  void SetOccupied(const Eigen::Vector3d& p_W, bool occupied);
  /// Forget everything (origin kept).
  void Clear();

  /// Index of the lowest-corner voxel.
  [[nodiscard]] Eigen::Vector3i OriginIndex() const { return win_.origin; }
  /// Voxels per axis.
  [[nodiscard]] int Size() const { return win_.n; }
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
  /// The occupied voxels now (reuses out's buffer).
  void CopyOccupancy(OccupancyBits* out) const;
  /// Calls f with the centre of every occupied voxel (index order, x fastest).
  void ForEachOccupied(const std::function<void(const Eigen::Vector3d& centre_W)>& f) const;

 private:
  [[nodiscard]] size_t Storage(int ix, int iy, int iz) const { return win_.Storage(ix, iy, iz); }
  [[nodiscard]] size_t Storage(const Eigen::Vector3i& i) const { return win_.Storage(i); }
  // window-relative index (x fastest, no wrap) of voxel index i inside the map
  [[nodiscard]] size_t Relative(const Eigen::Vector3i& i) const { return win_.Relative(i); }
  [[nodiscard]] bool Occupied(size_t s) const { return log_odds_[s] > threshold_; }
  [[nodiscard]] OccupancyView Occupancy() const { return {log_odds_.data(), threshold_}; }
  [[nodiscard]] double DistanceAt(size_t s) const;
  void ClearSlab(int axis, int lo, int hi);
  void CollectEndVoxels(const DepthImage& depth, const Eigen::Isometry3d& T_WC);
  void CastRays(const Eigen::Vector3d& p_WC);
  void FlagHits();
  void ApplyFlags();
  void ClearBoxes(const std::vector<Eigen::AlignedBox3d>& exclusion_W);

  // parameters and derived constants
  MapParams params_;
  float threshold_ = 0.f;
  float free_threshold_ = -0.4f;

  // state
  VoxelWindow win_;              // size and origin
  std::vector<float> log_odds_;  // (N^3), storage order
  mutable DistanceField field_;  // of the occupancy, pending the changes since its last update

  // scratch, reused between calls
  BackProjection projection_;       // a frame's pixels to end voxel keys
  std::vector<uint64_t> key_rows_;  // (3 x width) end voxel keys of two grid rows and one between
  EndVoxelSet ends_;                // a frame's end voxels, each once
  RayFlags rays_;                   // the voxels a frame's rays crossed and ended in
  std::vector<RayEnd> ray_ends_;    // a frame's end voxels in order (ray_walk "dda")
  RayScratch ray_scratch_;          // CastRaysDda's
  bool scalar_update_ = false;      // ApplyFlags without its AVX2 kernel (tests)
  ProjectiveFree projective_free_;  // free space without rays (free_space "projective")
  std::size_t last_inserted_ends_ = 0;
  std::size_t last_projected_voxels_ = 0;
};

/// Boxes of size params.clear_box_m centred on each tracked obstacle's
/// predicted centre at the frame's capture time t (s), for LocalMap::InsertDepth
/// (Sec. III-E "the voxels in the position of dynamic obstacles"): only
/// obstacles detected within params.clear_box_max_age_s before t, so a
/// pedestrian no longer in view does not erase the structure it passed.
[[nodiscard]] std::vector<Eigen::AlignedBox3d> ExclusionBoxes(const std::vector<ObstaclePrediction>& obstacles,
                                                              double t, const MapParams& params);

}  // namespace asaa::core
