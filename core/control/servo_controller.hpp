#pragma once
// The head (servo) angle loop and a rate limiter for gaze/yaw setpoints.

#include <Eigen/Core>

#include "core/messages.hpp"
#include "core/serialize.hpp"
#include "core/units.hpp"

namespace asaa::core {

struct ServoParams {
  static constexpr double kPi = core::kPi;
  double kp = 6.0;                 // angle error -> rate (1/s)
  double ki = 0.0;                 // (1/s^2)
  double kd = 0.1;                 // on the measured rate (-)
  double angle_min_rad = -(kPi + 2.0 * kPi / 8.0);  // cable limit (rad)
  double angle_max_rad = kPi + 2.0 * kPi / 8.0;     // cable limit (rad)
  double integrator_limit_rad_s = 0.3;    // bound of the I term (rad/s)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("kp", &kp, Check().NonNegative());
    a->Visit("ki", &ki, Check().NonNegative());
    a->Visit("kd", &kd, Check().NonNegative());
    a->Visit("angle_min_rad", &angle_min_rad, Check().In(-10.0, 10.0));
    a->Visit("angle_max_rad", &angle_max_rad, Check().In(-10.0, 10.0));
    a->Order("angle_min_rad", angle_min_rad, "angle_max_rad", angle_max_rad);
    a->Visit("integrator_limit_rad_s", &integrator_limit_rad_s, Check().NonNegative());
  }
};

/// PID on the head hinge angle; output is the hinge rate setpoint of the
/// servo's inner velocity loop. Hinge angles are not wrapped (cable limits).
class ServoController {
 public:
  /// rate_max_rad_s: the gaze rate limit (Sec. IV-A); encoder_step_deg: the
  /// calibrated encoder step, errors below half of it are not acted on.
  ServoController(const ServoParams& params, double rate_max_rad_s, double encoder_step_deg);
  void Reset();
  /// target clamped into [angle_min, angle_max]; rate saturated at rate_max.
  HeadCommand Update(double dt_s, double measured_angle_rad, double target_angle_rad);
  /// The hinge angle within the limits that points like target_rad (mod 2 pi)
  /// and is closest to current_rad; the clamped target if none is inside.
  [[nodiscard]] double NearestReachable(double target_rad, double current_rad) const;
  [[nodiscard]] const ServoParams& params() const { return params_; }
  [[nodiscard]] double rate_max_rad_s() const { return rate_max_rad_s_; }

 private:
  ServoParams params_;
  double rate_max_rad_s_;
  double encoder_step_rad_;
  double integral_ = 0.0;    // (rad/s)
  double prev_meas_ = 0.0;   // (rad)
  bool has_prev_ = false;
};

/// Moves a value towards a target at no more than rate_max per second.
class RateLimiter {
 public:
  explicit RateLimiter(double rate_max = 1.2);
  /// Jump to v (no rate limit), rate zero.
  void Reset(double v);
  /// One step of dt towards target; returns the new value.
  double Step(double target, double dt);
  /// As Step, for angles: moves the short way round, value wrapped to (-pi, pi].
  double StepAngle(double target_rad, double dt);
  [[nodiscard]] double value() const { return value_; }
  /// Rate of the last step (units/s).
  [[nodiscard]] double Rate() const { return rate_; }
  [[nodiscard]] double rate_max() const { return rate_max_; }

 private:
  double rate_max_;
  double value_ = 0.0;
  double rate_ = 0.0;
};

}  // namespace asaa::core
