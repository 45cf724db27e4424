#pragma once
// Detector standing in for YOLO (docs/ARCHITECTURE.md "One depth frame"): boxes
// from the rendered instance-id image, with jitter, misses that grow with
// distance and occlusion, and rare false positives on static geometry.
// Latency and rate are applied by sim::Sensors.

#include <functional>
#include <random>
#include <vector>

#include "core/messages.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensor_params.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

class DetectorModel {
 public:
  DetectorModel(const DetectorParams& params, const core::CameraIntrinsics& K);

  /// The least cull depth (m) of a frame whose boxes are the full scene's,
  /// with pedestrians of bounding radius at most ped_bound_r (m;
  /// Renderer::PedestrianBoundRadius): every point of a pedestrian lies within
  /// 2 ped_bound_r in depth of each other one.
  [[nodiscard]] static double CullDepth(const DetectorParams& p, double ped_bound_r) {
    return p.max_range_m + 2.0 * ped_bound_r;
  }

  /// One box per pedestrian instance with >= min_visible_px pixels (unless
  /// missed). The occluded fraction is 1 - (box height / expected height) x
  /// (box width / expected minimum width), each ratio clamped to [0, 1], the
  /// expectations from the median depth and the person's size: from `peds`
  /// when given (matched by id), else 1.75 m x 0.25 m. Truncation at the
  /// image border counts as occlusion. The frame needs its instance ids
  /// (Renderer::RenderDepthId); throws std::invalid_argument without them.
  ///
  /// A frame rendered with depth culling (DepthIdFrame::cull_depth_m finite)
  /// gives the boxes of the full scene when its cull depth is at least
  /// CullDepth: a pedestrian with a pixel beyond it has every pixel
  /// beyond max_range_m, in either frame, and gets no box nor a draw. False
  /// positives fall on the full scene's static pixels: full_frame renders it,
  /// called only when the culled frame cannot decide (no static pixel within
  /// its cull depth, or a false positive to place).
  std::vector<core::BoundingBox> Detect(const DepthIdFrame& frame, std::mt19937_64* rng,
                                        const std::vector<PedestrianState>* peds = nullptr,
                                        const std::function<const DepthIdFrame&()>& full_frame = {}) const;

  /// Miss probability at median depth z with occluded fraction occ in [0, 1].
  [[nodiscard]] double MissProbability(double z_m, double occluded_fraction) const;

 private:
  DetectorParams p_;
  core::CameraIntrinsics K_;
};

}  // namespace asaa::sim
