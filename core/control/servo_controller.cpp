#include "core/control/servo_controller.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/units.hpp"

namespace asaa::core {

namespace {

constexpr double kTwoPi = 2.0 * kPi;

}  // namespace

ServoController::ServoController(const ServoParams& params, double rate_max_rad_s, double encoder_step_deg)
    : params_(params), rate_max_rad_s_(rate_max_rad_s), encoder_step_rad_(DegToRad(encoder_step_deg)) {
  if (params_.angle_min_rad >= params_.angle_max_rad)
    throw std::invalid_argument("servo: angle_min_rad must be below angle_max_rad");
  if (!(rate_max_rad_s > 0.0)) throw std::invalid_argument("servo: the rate limit must be positive");
}

void ServoController::Reset() {
  integral_ = 0.0;
  prev_meas_ = 0.0;
  has_prev_ = false;
}

HeadCommand ServoController::Update(double dt_s, double measured_angle_rad,
                                    double target_angle_rad) {
  const ServoParams& P = params_;
  const double dt = std::max(dt_s, 1e-6);
  const double target = std::clamp(target_angle_rad, P.angle_min_rad, P.angle_max_rad);
  double err = target - measured_angle_rad;
  // the encoder cannot see below one step: a dead band of half a step
  if (std::abs(err) < 0.5 * encoder_step_rad_) err = 0.0;
  if (!has_prev_) {
    prev_meas_ = measured_angle_rad;
    has_prev_ = true;
  }
  const double meas_rate = (measured_angle_rad - prev_meas_) / dt;
  prev_meas_ = measured_angle_rad;
  const double unsat = P.kp * err + integral_ - P.kd * meas_rate;
  const double rate = std::clamp(unsat, -rate_max_rad_s_, rate_max_rad_s_);
  // integrate only while not saturated (anti-windup)
  if (rate == unsat) {
    integral_ = std::clamp(integral_ + P.ki * err * dt, -P.integrator_limit_rad_s,
                           P.integrator_limit_rad_s);
  }
  HeadCommand cmd;
  cmd.rate_rad_s = rate;
  return cmd;
}

double ServoController::NearestReachable(double target_rad, double current_rad) const {
  const ServoParams& P = params_;
  double best = std::clamp(target_rad, P.angle_min_rad, P.angle_max_rad);
  double best_d = 1e300;
  bool found = false;
  const double base = current_rad + WrapPi(target_rad - current_rad);
  for (int k = -2; k <= 2; ++k) {
    const double c = base + k * kTwoPi;
    if (c < P.angle_min_rad || c > P.angle_max_rad) continue;
    const double d = std::abs(c - current_rad);
    if (!found || d < best_d) {
      best = c;
      best_d = d;
      found = true;
    }
  }
  return best;
}

RateLimiter::RateLimiter(double rate_max) : rate_max_(rate_max) {
  if (!(rate_max > 0.0)) throw std::invalid_argument("rate limiter: rate_max must be positive");
}

void RateLimiter::Reset(double v) {
  value_ = v;
  rate_ = 0.0;
}

double RateLimiter::Step(double target, double dt) {
  const double max_step = rate_max_ * std::max(dt, 0.0);
  const double step = std::clamp(target - value_, -max_step, max_step);
  value_ += step;
  rate_ = dt > 0.0 ? step / dt : 0.0;
  return value_;
}

double RateLimiter::StepAngle(double target_rad, double dt) {
  const double max_step = rate_max_ * std::max(dt, 0.0);
  const double step = std::clamp(WrapPi(target_rad - value_), -max_step, max_step);
  value_ = WrapPi(value_ + step);
  rate_ = dt > 0.0 ? step / dt : 0.0;
  return value_;
}

}  // namespace asaa::core
