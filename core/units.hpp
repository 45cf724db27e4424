#pragma once
// Angles and physical constants shared by the robot modules and the simulator.

#include <cmath>

#include <Eigen/Geometry>

namespace asaa::core {

constexpr double kPi = 3.14159265358979323846;
/// Gravity: the default of the physics (`physics.gravity_mps2`) and of the
/// robot's calibration, and the motion primitives' feasibility check (m/s^2).
constexpr double kGravity_mps2 = 9.81;

/// Degrees to radians and back, as x * pi / 180 and x * 180 / pi (in that
/// order of operations, so every former inline conversion gives the same bits).
constexpr double DegToRad(double deg) { return deg * kPi / 180.0; }
constexpr double RadToDeg(double rad) { return rad * 180.0 / kPi; }

/// Wrap an angle (rad) to (-pi, pi].
inline double WrapPi(double a) {
  if (a > -kPi && a <= kPi) return a;  // the common case, exact
  // one turn away: for pi < |a| <= 4 pi, a -+ 2 pi is exact (Sterbenz) and,
  // when it lands in (-pi, pi], it is what the remainder below gives (but
  // for the sign of a zero, which the remainder takes from a)
  const double w1 = a > 0.0 ? a - 2.0 * kPi : a + 2.0 * kPi;
  if (w1 > -kPi && w1 <= kPi && w1 != 0.0) return w1;
  double w = std::remainder(a, 2.0 * kPi);  // [-pi, pi]
  if (w <= -kPi) w += 2.0 * kPi;
  return w;
}

/// Signed difference a - b wrapped to (-pi, pi] (rad).
inline double AngleDiff(double a, double b) { return WrapPi(a - b); }

/// Heading of a rotation: the yaw of its x axis in the xy plane (rad).
inline double YawOf(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

}  // namespace asaa::core
