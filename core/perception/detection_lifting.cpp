#include "core/perception/detection_lifting.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace asaa::core {

std::optional<LiftedObstacle> LiftDetection(const BoundingBox& box, const DepthImage& depth,
                                            const Eigen::Isometry3d& T_WC,
                                            const LiftingParams& params, double max_depth_m) {
  const CameraIntrinsics& K = depth.K;
  if (K.width <= 0 || K.height <= 0 || K.fx <= 0.0 || K.fy <= 0.0) return std::nullopt;
  if (depth.depth_m.size() != static_cast<std::size_t>(K.width) * static_cast<std::size_t>(K.height))
    return std::nullopt;
  if (!(box.u_max > box.u_min) || !(box.v_max > box.v_min)) return std::nullopt;

  // collect valid depths in the window around the box centre
  const double uc = 0.5 * (box.u_min + box.u_max);
  const double vc = 0.5 * (box.v_min + box.v_max);
  const int iu = static_cast<int>(std::floor(uc));
  const int iv = static_cast<int>(std::floor(vc));
  const int h = std::max(0, params.window_half_px);
  std::vector<float> valid;
  valid.reserve(static_cast<std::size_t>((2 * h + 1) * (2 * h + 1)));
  int window_px = 0;
  for (int v = iv - h; v <= iv + h; ++v) {
    for (int u = iu - h; u <= iu + h; ++u) {
      if (u < 0 || v < 0 || u >= K.width || v >= K.height) continue;
      ++window_px;
      const float d = depth.At(u, v);
      if (std::isfinite(d) && d >= params.min_depth_m && d <= max_depth_m) valid.push_back(d);
    }
  }
  if (window_px == 0 || valid.empty() ||
      static_cast<double>(valid.size()) < params.min_valid_fraction * window_px)
    return std::nullopt;

  // depth estimate: the median of the valid pixels. The paper averages; a mean
  // is pulled by background pixels that leak into the window at the edges of a
  // person (far) and by stereo speckle. The median ignores any minority of
  // such outliers on either side without biasing towards the near noise tail
  // as a low percentile would; pedestrians fill the centre of their box, so the
  // person is the majority there.
  const std::size_t n = valid.size();
  std::nth_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n / 2), valid.end());
  double d = valid[n / 2];
  if (n % 2 == 0) {
    const float lower = *std::max_element(valid.begin(), valid.begin() + static_cast<std::ptrdiff_t>(n / 2));
    d = 0.5 * (d + lower);
  }

  // horizontal geometry: central ray, angular half-width alpha of the box
  const double yl = -(box.u_min - K.cx) / K.fx;  // tan of the left edge's bearing (y/x)
  const double yr = -(box.u_max - K.cx) / K.fx;
  const double yc = -(uc - K.cx) / K.fx;
  const double alpha = 0.5 * std::abs(std::atan(yl) - std::atan(yr));
  const double phi = std::atan(yc);  // bearing of the centre ray in the camera's xy plane
  // the visible surface is the front of the cylinder: along the centre ray, the
  // axis lies r further, and the silhouette's tangent rays give sin(alpha) = r / rho
  const double rho_front = d / std::cos(phi);
  const double s = std::min(std::sin(alpha), 0.95);
  const double r = rho_front * s / (1.0 - s);
  const double rho_axis = rho_front + r;
  const double x_axis = rho_axis * std::cos(phi);
  const double y_axis = rho_axis * std::sin(phi);

  // vertical extent: the silhouette's top and bottom come from the near rim when
  // the rim is above (top) / below (bottom) the camera, else from the far rim
  const double x_near = x_axis - r;
  const double x_far = x_axis + r;
  auto EdgeZ = [&](double v_px, bool top) {
    const double slope = -(v_px - K.cy) / K.fy;  // z / x along the edge's ray
    const bool near_rim = top ? slope >= 0.0 : slope <= 0.0;
    return slope * (near_rim ? x_near : x_far);
  };
  const double z_top = EdgeZ(box.v_min, true);
  const double z_bot = EdgeZ(box.v_max, false);

  LiftedObstacle out;
  out.stamp_s = depth.stamp_s;
  out.radius_m = r;
  out.height_m = std::max(0.0, z_top - z_bot);
  out.depth_m = d;
  const Eigen::Vector3d p_C(x_axis, y_axis, 0.5 * (z_top + z_bot));
  out.p_W = T_WC * p_C;
  return out;
}

}  // namespace asaa::core
