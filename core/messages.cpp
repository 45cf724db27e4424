#include "core/messages.hpp"

#include <cmath>

namespace asaa::core {

CameraIntrinsics CameraIntrinsics::FromFov(int width, int height, double hfov_rad) {
  CameraIntrinsics K;
  K.width = width;
  K.height = height;
  K.fx = 0.5 * width / std::tan(0.5 * hfov_rad);
  K.fy = K.fx;
  K.cx = 0.5 * width;
  K.cy = 0.5 * height;
  return K;
}

double CameraIntrinsics::HorizontalFov() const { return 2.0 * std::atan(0.5 * width / fx); }

bool CameraIntrinsics::Project(const Eigen::Vector3d& p_C, Eigen::Vector2d* uv) const {
  if (p_C.x() <= 1e-9) return false;
  (*uv)(0) = cx - fx * p_C.y() / p_C.x();
  (*uv)(1) = cy - fy * p_C.z() / p_C.x();
  return true;
}

Eigen::Vector3d CameraIntrinsics::BackProject(double u, double v, double depth_m) const {
  return {depth_m, -(u - cx) * depth_m / fx, -(v - cy) * depth_m / fy};
}

}  // namespace asaa::core
