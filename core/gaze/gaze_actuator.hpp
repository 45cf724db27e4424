#pragma once
// What turns the camera toward a gaze target (paper Sec. II, IV-A): the servo
// on the neck with the body yaw held, or the body yaw with the neck locked.
// Each owns the gaze rate limit (1.2 rad/s) and the coordinate a gaze planner
// plans in; the pipeline holds one, chosen at construction, and never asks
// which it is.

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/control/flight_controller.hpp"
#include "core/control/servo_controller.hpp"
#include "core/gaze/gaze_planner.hpp"
#include "core/messages.hpp"

namespace asaa::core {

enum class ActuatorKind { kServo, kBodyYaw };
constexpr std::array<const char*, 2> EnumNames(ActuatorKind) { return {"servo", "body_yaw"}; }

/// Throws std::invalid_argument listing the valid names.
[[nodiscard]] ActuatorKind ParseActuator(const std::string& name);

/// Where the camera axis should point.
struct GazeTarget {
  double yaw_W = 0.0;  // world yaw of the camera axis (rad)
  // the same direction in the actuator's coordinate (Coordinate()), when the
  // planner chose one of several that point alike (a hinge angle beyond pi
  // within the cable limits); none: the actuator picks the nearest one
  std::optional<double> angle_rad;
};

class GazeActuator {
 public:
  virtual ~GazeActuator();
  [[nodiscard]] virtual ActuatorKind Kind() const = 0;
  /// The coordinate gaze planners plan in for it: hinge angles relative to
  /// the body within the cable limits (servo), world yaw (body yaw).
  [[nodiscard]] virtual GazeCoordinate Coordinate() const = 0;
  /// xi_0: the camera's current direction in that coordinate, from the
  /// newest body yaw and encoder angle (rad).
  [[nodiscard]] virtual double Current(double body_yaw_W, double hinge_rad) const = 0;
  /// The first pose: the body yaw the servo holds and the yaw limiter's
  /// start. Returns the starting target in the actuator's coordinate.
  virtual double Start(double body_yaw_W) = 0;
  /// A new target; returns it in the actuator's coordinate (xi_{t-1} of the next plan).
  virtual double SetTarget(const GazeTarget& target, double body_yaw_W, double hinge_rad) = 0;
  /// The yaw and yaw rate of the flight setpoint for one control period.
  virtual void StepYaw(double dt_s, FlightSetpoint* setpoint) = 0;
  /// The hinge rate command for one servo period.
  virtual HeadCommand StepHead(double dt_s, double hinge_rad) = 0;
  /// After a crash reset: controller state cleared, the yaw limiter at body_yaw_W
  /// (or at the held yaw) when a pose has arrived.
  virtual void Reset(std::optional<double> body_yaw_W) = 0;
  /// True when the hinge stays at 0 (the body turns the camera).
  [[nodiscard]] bool HeadLocked() const { return Kind() == ActuatorKind::kBodyYaw; }
  /// The rate limit it realises targets under (rad/s).
  [[nodiscard]] virtual double RateMax() const = 0;
};

/// An actuator of `kind`; the servo's loop gains are `servo`, its encoder step
/// the calibrated one, the rate limit rate_max_rad_s for either kind.
[[nodiscard]] std::unique_ptr<GazeActuator> MakeGazeActuator(ActuatorKind kind, const ServoParams& servo,
                                                             double rate_max_rad_s, double encoder_step_deg);

}  // namespace asaa::core
