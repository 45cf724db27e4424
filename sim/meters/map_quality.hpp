#pragma once
// A map-quality meter: compares the robot's local map with the world's true
// static geometry (a measurement, so sim side only; core/ never sees it).
// Precision asks whether what the map holds is really there, recall whether
// what is really there and was seen is held.

#include <functional>

#include <Eigen/Core>

#include "core/pipeline.hpp"  // the map, through the pipeline's public interface
#include "sim/config/world_config.hpp"

namespace asaa::sim {

/// Signed distance (m) from p_W to the world's static geometry: every object of
/// WorldConfig::objects (boxes with centre `position`, `size`, `yaw_deg` about z;
/// cylinders with centre `position`, `radius`, `height`, axis z) and, when
/// with_ground, the ground half-space z <= 0. Negative inside.
double StaticSignedDistance(const WorldConfig& world, const Eigen::Vector3d& p_W, bool with_ground);

/// A false occupied voxel this close to static geometry is "near static" (m).
inline constexpr double kNearStaticM = 0.36;

/// max_occupied_sdf_m is exact up to this distance and clamped to it (m).
inline constexpr double kMaxSdfCapM = 1.0;

struct MapQualitySample {
  int occupied = 0;             // occupied voxels in the robot's map
  int occupied_near_truth = 0;  // of those, centre within one voxel edge of static geometry
                                // (objects or ground): sdf(centre) <= resolution
  int surface_seen = 0;         // true object-surface voxels (|sdf(centre)| <= resolution / 2,
                                // objects only, no ground) whose centre is within recall_radius_m
                                // of p_WB (and in view, see MeasureMapQuality) and whose
                                // log-odds != 0 (seen at least once since it entered the map)
  int surface_occupied = 0;     // of those, occupied
  // the occupied voxels that are not near truth, by what they are (the first that holds)
  int false_pedestrian = 0;     // centre in a walker's body or its recent path (is_walker)
  int false_near_static = 0;    // sdf(centre) <= kNearStaticM
  int false_floating = 0;       // the rest: in free space
  double max_occupied_sdf_m = 0.0;  // largest sdf(centre) over the occupied voxels, at most
                                    // kMaxSdfCapM (m), 0: none
  /// occupied_near_truth / occupied (1 when occupied == 0).
  [[nodiscard]] double Precision() const;
  /// surface_occupied / surface_seen (NaN when surface_seen == 0).
  [[nodiscard]] double Recall() const;
};

/// Restricts recall to some voxels (e.g. those in the camera's view): called
/// with a voxel centre in W, true to count it.
using VoxelFilter = std::function<bool(const Eigen::Vector3d& centre_W)>;

/// Compares the robot's map with the truth (a measurement: sim side only).
/// Recall counts the surface voxels within recall_radius_m of p_WB for which
/// in_view (when given) is true.
/// is_walker (when given) marks the voxel centres in a walker's body or path.
MapQualitySample MeasureMapQuality(const core::LocalMap& map, const WorldConfig& world,
                                   const Eigen::Vector3d& p_WB, double recall_radius_m,
                                   const VoxelFilter& in_view = {}, const VoxelFilter& is_walker = {});

}  // namespace asaa::sim
