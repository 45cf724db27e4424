#include "core/gaze/sud.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace asaa::core {

SudHitRule EffectiveHitRule(const SudParams& p, GazeForm cost_form) {
  return p.hit_rule.value_or(cost_form == GazeForm::kAuthors ? SudHitRule::kAuthors : SudHitRule::kNearest);
}

SudMissForm EffectiveMissForm(const SudParams& p, GazeForm cost_form) {
  return p.miss_form.value_or(cost_form == GazeForm::kAuthors ? SudMissForm::kAuthors : SudMissForm::kPaper);
}

Sud::Sud(const SudParams& params, GazeForm cost_form, double depth_range_m)
    : params_(params), depth_range_m_(depth_range_m) {
  if (!(params_.resolution_rad > 0.0) || params_.resolution_rad > kPi)
    throw std::invalid_argument("sud.resolution_rad must be in (0, pi], got " +
                                std::to_string(params_.resolution_rad));
  if (!(params_.l_min <= params_.l_max))
    throw std::invalid_argument("sud.l_min must not exceed sud.l_max");
  if (!(depth_range_m_ > 0.0)) throw std::invalid_argument("the SUD's depth range L_h must be > 0");
  hit_rule_ = EffectiveHitRule(params_, cost_form);
  miss_form_ = EffectiveMissForm(params_, cost_form);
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

namespace {

// the authors' neighbours on each side of the nearest direction: m pieces in
// the FOV, floor(theta_h / delta), made odd; (m - 1) / 2 a side
int AuthorsNeighbours(double hfov_rad, double step_rad) {
  int m = static_cast<int>(hfov_rad / step_rad);
  if (m % 2 == 0) m -= 1;
  return m < 1 ? 0 : (m - 1) / 2;
}

// |i - j| around a ring of n
int RingDistance(int i, int j, int n) {
  const int d = std::abs(i - j) % n;
  return std::min(d, n - d);
}

}  // namespace

bool Sud::IsHit(int i, double camera_yaw_W, double hfov_rad) const {
  switch (hit_rule_) {
    case SudHitRule::kNearest:
      return i == Index(camera_yaw_W);
    case SudHitRule::kHalfFov:
      return std::abs(AngleDiff(Direction(i), camera_yaw_W)) <= 0.5 * hfov_rad;
    case SudHitRule::kAuthors:
      return RingDistance(i, Index(camera_yaw_W), Size()) <= AuthorsNeighbours(hfov_rad, step_);
  }
  return false;
}

double Sud::Increment(int i, const Eigen::Vector3d& dp_W, double camera_yaw_W, double hfov_rad,
                      const Eigen::Vector2d& v_W) const {
  const auto k = static_cast<std::size_t>(i);
  const bool hit = IsHit(i, camera_yaw_W, hfov_rad);  // eq:hit
  if (miss_form_ == SudMissForm::kAuthors)
    return hit ? params_.l_hit
               : -std::max(params_.authors_miss_min, params_.authors_miss_per_mps * v_W.cwiseAbs().maxCoeff());
  const double l = hit ? params_.l_hit : params_.l_miss;
  // eq:L: horizontal motion towards d_i lowers it, vertical motion lowers all
  const double along = dp_W.x() * cos_[k] + dp_W.y() * sin_[k];
  return -params_.eps1 * along / depth_range_m_ - params_.eps2 * std::abs(dp_W.z()) + l;
}

void Sud::Update(const Eigen::Vector3d& dp_W, double camera_yaw_W, double hfov_rad, const Eigen::Vector2d& v_W) {
  const int n = Size();
  const int nearest = Index(camera_yaw_W);
  const int neighbours = hit_rule_ == SudHitRule::kAuthors ? AuthorsNeighbours(hfov_rad, step_) : 0;
  const double yaw = WrapPi(camera_yaw_W);
  // eq:hit, the arithmetic of IsHit() with the camera's index hoisted
  auto hit = [&](int i) {
    if (hit_rule_ == SudHitRule::kHalfFov) {
      double diff = Direction(i) - yaw;  // in [-pi, 3 pi)
      if (diff > kPi) diff -= 2.0 * kPi;
      return std::abs(diff) <= 0.5 * hfov_rad;
    }
    return RingDistance(i, nearest, n) <= neighbours;
  };
  if (miss_form_ == SudMissForm::kAuthors) {
    // one miss for every direction out of view, scaled by speed; no displacement terms
    const double miss = std::max(params_.authors_miss_min, params_.authors_miss_per_mps * v_W.cwiseAbs().maxCoeff());
    for (int i = 0; i < n; ++i) {
      double& v = values_[static_cast<std::size_t>(i)];
      v = std::max(std::min(v + (hit(i) ? params_.l_hit : -miss), params_.l_max), params_.l_min);  // eq:update
    }
    return;
  }
  // the same arithmetic as Increment(), hoisted out of the loop
  const double vertical = params_.eps2 * std::abs(dp_W.z());
  const double kx = params_.eps1 * dp_W.x() / depth_range_m_;
  const double ky = params_.eps1 * dp_W.y() / depth_range_m_;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double inc = -(kx * cos_[k] + ky * sin_[k]) - vertical + (hit(i) ? params_.l_hit : params_.l_miss);  // eq:L
    double& v = values_[k];
    v = std::max(std::min(v + inc, params_.l_max), params_.l_min);  // eq:update
  }
}

void Sud::Reset() { std::fill(values_.begin(), values_.end(), 0.0); }

}  // namespace asaa::core
