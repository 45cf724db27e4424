#include "core/gaze/sud.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace asaa::core {

Sud::Sud(const SudParams& params) : params_(params) {
  if (!(params_.resolution_rad > 0.0) || params_.resolution_rad > kPi)
    throw std::invalid_argument("sud.resolution_rad must be in (0, pi], got " +
                                std::to_string(params_.resolution_rad));
  if (!(params_.l_min <= params_.l_max))
    throw std::invalid_argument("sud.l_min must not exceed sud.l_max");
  if (!(params_.depth_range_m > 0.0))
    throw std::invalid_argument("sud.depth_range_m must be > 0");
  if (params_.hit_rule != "half_fov" && params_.hit_rule != "nearest")
    throw std::invalid_argument("sud.hit_rule must be one of \"half_fov\", \"nearest\", got \"" +
                                params_.hit_rule + "\"");
  nearest_ = params_.hit_rule == "nearest";
  const int n = std::max(1, static_cast<int>(std::lround(2.0 * kPi / params_.resolution_rad)));
  step_ = 2.0 * kPi / n;
  values_.assign(static_cast<std::size_t>(n), 0.0);
  cos_.resize(values_.size());
  sin_.resize(values_.size());
  for (int i = 0; i < n; ++i) {
    cos_[static_cast<std::size_t>(i)] = std::cos(i * step_);
    sin_[static_cast<std::size_t>(i)] = std::sin(i * step_);
  }
}

int Sud::Index(double yaw_W) const {
  const int n = Size();
  const double a = yaw_W - 2.0 * kPi * std::floor(yaw_W / (2.0 * kPi));  // [0, 2 pi]
  int i = static_cast<int>(std::lround(a / step_));
  if (i >= n) i -= n;
  if (i < 0) i += n;
  return i;
}

double Sud::Increment(int i, const Eigen::Vector3d& dp_W, double camera_yaw_W,
                      double hfov_rad) const {
  const auto k = static_cast<std::size_t>(i);
  // eq:hit: direction within half the FOV of the camera axis
  const bool hit = nearest_ ? i == Index(camera_yaw_W)
                           : std::abs(AngleDiff(Direction(i), camera_yaw_W)) <= 0.5 * hfov_rad;
  const double l = hit ? params_.l_hit : params_.l_miss;
  // eq:L: horizontal motion towards d_i lowers it, vertical motion lowers all
  const double along = dp_W.x() * cos_[k] + dp_W.y() * sin_[k];
  return -params_.eps1 * along / params_.depth_range_m - params_.eps2 * std::abs(dp_W.z()) + l;
}

void Sud::Update(const Eigen::Vector3d& dp_W, double camera_yaw_W, double hfov_rad) {
  const int n = Size();
  // the same arithmetic as Increment(), hoisted out of the loop
  const double vertical = params_.eps2 * std::abs(dp_W.z());
  const double kx = params_.eps1 * dp_W.x() / params_.depth_range_m;
  const double ky = params_.eps1 * dp_W.y() / params_.depth_range_m;
  const double yaw = WrapPi(camera_yaw_W);
  const int nearest = Index(camera_yaw_W);
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    double diff = Direction(i) - yaw;  // in [-pi, 3 pi)
    if (diff > kPi) diff -= 2.0 * kPi;
    const bool hit = nearest_ ? i == nearest : std::abs(diff) <= 0.5 * hfov_rad;  // eq:hit
    const double inc = -(kx * cos_[k] + ky * sin_[k]) - vertical + (hit ? params_.l_hit : params_.l_miss);  // eq:L
    double& v = values_[k];
    v = std::max(std::min(v + inc, params_.l_max), params_.l_min);  // eq:update
  }
}

void Sud::Reset() { std::fill(values_.begin(), values_.end(), 0.0); }

}  // namespace asaa::core
