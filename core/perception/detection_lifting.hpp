#pragma once
// From a 2-D detection box and the aligned depth image to a world-frame
// cylinder (paper Sec. III-D).

#include <optional>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/serialize.hpp"

namespace asaa::core {

struct LiftingParams {
  int window_half_px = 3;           // depth window around the box centre: (2h+1)^2 pixels (px)
  double min_depth_m = 0.2;         // depths below are invalid (m)
  double min_valid_fraction = 0.3;  // of the window's pixels with valid depth, else no result (-)
  // people stand on the floor (z = 0): the cylinder spans [0, top of the box], at
  // least min_person_height_m tall (boxes cut by the image border or occluders
  // under-estimate it); a top outside [min, max] is not a person and is dropped
  bool person_on_floor = true;
  double min_person_height_m = 1.5;
  double max_person_height_m = 2.5;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("window_half_px", &window_half_px, Check().In(0, 50));
    a->Visit("min_depth_m", &min_depth_m, Check().NonNegative());
    a->Visit("min_valid_fraction", &min_valid_fraction, Check().In(0.0, 1.0));
    a->Visit("person_on_floor", &person_on_floor);
    a->Visit("min_person_height_m", &min_person_height_m, Check().In(0.1, 5.0));
    a->Visit("max_person_height_m", &max_person_height_m, Check().In(0.1, 10.0));
    a->Order("min_person_height_m", min_person_height_m, "max_person_height_m", max_person_height_m);
  }
};

struct LiftedObstacle {
  double stamp_s = 0.0;                          // time of the image (s)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero(); // cylinder centre: axis point at mid-height (m)
  double radius_m = 0.0;
  double height_m = 0.0;
  double depth_m = 0.0;                          // estimated depth of the visible surface (m, along the optical axis)
};

/// Lift one box: median depth in a window at the box centre (the visible front
/// surface), pinhole back-projection, radius from the box's angular width
/// (tangent rays: sin(alpha) = r / range of the axis), height from its top and
/// bottom rows; the centre is the front point pushed back by r along the ray.
/// The vertical geometry assumes the optical axis roughly horizontal (the head
/// only yaws). A box cut by the image border gives a truncated cylinder. T_WC: camera link pose (C is FLU, x along the optical axis) at
/// the image's capture time. nullopt when the window has too little valid depth.
/// stamp_s of the result is depth.stamp_s; the caller may overwrite it with T'.
/// max_depth_m: L_h, the calibrated valid depth; deeper pixels are invalid (m).
std::optional<LiftedObstacle> LiftDetection(const BoundingBox& box, const DepthImage& depth,
                                            const Eigen::Isometry3d& T_WC,
                                            const LiftingParams& params, double max_depth_m = 10.0);

}  // namespace asaa::core
