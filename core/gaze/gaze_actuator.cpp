#include "core/gaze/gaze_actuator.hpp"

#include <stdexcept>

#include "core/units.hpp"

namespace asaa::core {

GazeActuator::~GazeActuator() = default;

ActuatorKind ParseActuator(const std::string& name) {
  if (name == "servo") return ActuatorKind::kServo;
  if (name == "body_yaw") return ActuatorKind::kBodyYaw;
  throw std::invalid_argument("unknown gaze actuator \"" + name + "\" (valid: servo, body_yaw)");
}

namespace {

// The camera on the neck's hinge; the body holds the yaw of the first pose.
class ServoActuator final : public GazeActuator {
 public:
  ServoActuator(const ServoParams& p, double rate_max, double encoder_step_deg)
      : servo_(p, rate_max, encoder_step_deg) {}
  ActuatorKind Kind() const override { return ActuatorKind::kServo; }
  GazeCoordinate Coordinate() const override { return GazeCoordinate::kHinge; }
  double Current(double /*body_yaw_W*/, double hinge_rad) const override { return hinge_rad; }
  double Start(double body_yaw_W) override {
    yaw_hold_W_ = body_yaw_W;
    target_rad_ = 0.0;
    return target_rad_;
  }
  double SetTarget(const GazeTarget& t, double body_yaw_W, double hinge_rad) override {
    target_rad_ = t.angle_rad ? *t.angle_rad : servo_.NearestReachable(WrapPi(t.yaw_W - body_yaw_W), hinge_rad);
    return target_rad_;
  }
  void StepYaw(double /*dt_s*/, FlightSetpoint* sp) override { sp->yaw_rad = yaw_hold_W_; }
  HeadCommand StepHead(double dt_s, double hinge_rad) override {
    return servo_.Update(dt_s, hinge_rad, target_rad_);
  }
  void Reset(std::optional<double> /*body_yaw_W*/) override { servo_.Reset(); }
  double RateMax() const override { return servo_.rate_max_rad_s(); }

 private:
  ServoController servo_;
  double yaw_hold_W_ = 0.0;  // (rad)
  double target_rad_ = 0.0;  // hinge angle (rad)
};

// The camera fixed to the body: the gaze target becomes the yaw setpoint,
// under the rate limit; the hinge is held at 0.
class BodyYawActuator final : public GazeActuator {
 public:
  BodyYawActuator(const ServoParams& p, double rate_max, double encoder_step_deg)
      : servo_(p, rate_max, encoder_step_deg), limiter_(rate_max) {}
  ActuatorKind Kind() const override { return ActuatorKind::kBodyYaw; }
  GazeCoordinate Coordinate() const override { return GazeCoordinate::kWorldYaw; }
  double Current(double body_yaw_W, double /*hinge_rad*/) const override { return body_yaw_W; }
  double Start(double body_yaw_W) override {
    limiter_.Reset(body_yaw_W);
    target_W_ = body_yaw_W;
    return target_W_;
  }
  double SetTarget(const GazeTarget& t, double /*body_yaw_W*/, double /*hinge_rad*/) override {
    target_W_ = t.angle_rad ? *t.angle_rad : WrapPi(t.yaw_W);
    return target_W_;
  }
  void StepYaw(double dt_s, FlightSetpoint* sp) override {
    sp->yaw_rad = limiter_.StepAngle(target_W_, dt_s);
    sp->yaw_rate_rad_s = limiter_.Rate();
  }
  HeadCommand StepHead(double dt_s, double hinge_rad) override { return servo_.Update(dt_s, hinge_rad, 0.0); }
  void Reset(std::optional<double> body_yaw_W) override {
    servo_.Reset();
    if (body_yaw_W) limiter_.Reset(*body_yaw_W);
  }
  double RateMax() const override { return limiter_.rate_max(); }

 private:
  ServoController servo_;
  RateLimiter limiter_;
  double target_W_ = 0.0;  // world yaw, unwrapped as planned (rad)
};

}  // namespace

std::unique_ptr<GazeActuator> MakeGazeActuator(ActuatorKind kind, const ServoParams& servo, double rate_max_rad_s,
                                               double encoder_step_deg) {
  if (kind == ActuatorKind::kServo) return std::make_unique<ServoActuator>(servo, rate_max_rad_s, encoder_step_deg);
  return std::make_unique<BodyYawActuator>(servo, rate_max_rad_s, encoder_step_deg);
}

}  // namespace asaa::core
