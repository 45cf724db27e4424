#pragma once
// Minimum-jerk state-to-state motion primitives after Mueller, Hehn and
// D'Andrea, "A computationally efficient motion primitive for quadrocopter
// trajectory generation" (the paper's ref. MullerStatetoState).

#include <array>

#include <Eigen/Core>

#include "core/units.hpp"

namespace asaa::core {

/// Which end components of a primitive are fixed (true) or free (false),
/// per axis x, y, z (MotionPrimitive::EndMask).
struct PrimitiveEndMask {
  std::array<bool, 3> pos{true, true, true};
  std::array<bool, 3> vel{true, true, true};
  std::array<bool, 3> acc{true, true, true};
};

/// One primitive: three independent per-axis quintics (minimum integral of
/// squared jerk) over [0, T], each end component of position, velocity and
/// acceleration fixed or free. Time t is relative to the primitive's start.
class MotionPrimitive {
 public:
  /// Which end components are fixed (true) or free (false), per axis x, y, z.
  using EndMask = PrimitiveEndMask;
  enum class Feasibility { kFeasible, kInfeasible, kIndeterminable };

  /// A zero-length primitive that stays at the origin.
  MotionPrimitive() = default;

  /// Closed-form solution from (p0, v0, a0) to (pf, vf, af) in duration_s (> 0);
  /// free end components are left to the optimiser (their targets ignored).
  static MotionPrimitive Solve(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                               const Eigen::Vector3d& a0, const Eigen::Vector3d& pf,
                               const Eigen::Vector3d& vf, const Eigen::Vector3d& af,
                               double duration_s, const EndMask& mask = {});

  [[nodiscard]] Eigen::Vector3d Position(double t) const;      // (m)
  [[nodiscard]] Eigen::Vector3d Velocity(double t) const;      // (m/s)
  [[nodiscard]] Eigen::Vector3d Acceleration(double t) const;  // (m/s^2)
  [[nodiscard]] Eigen::Vector3d Jerk(double t) const;          // (m/s^3)
  [[nodiscard]] double Duration() const { return duration_s_; }
  /// Integral over [0, T] of the squared jerk, summed over the axes (m^2/s^5).
  [[nodiscard]] double Cost() const;

  /// Mass-normalised thrust |a - g| at t (m/s^2), gravity along -z of W.
  [[nodiscard]] double Thrust(double t) const;

  /// Mueller's recursive interval test: thrust in [f_min, f_max] and the
  /// roll/pitch body rate below w_max over the whole primitive. Sections are
  /// halved until they are shorter than min_dt_s, then kIndeterminable.
  /// kFeasible is a guarantee; kInfeasible is certain (thrust only).
  [[nodiscard]] Feasibility CheckInputFeasibility(double f_min_mps2, double f_max_mps2,
                                                  double w_max_rad_s, double min_dt_s) const;

  /// Per-axis coefficients: jerk(t) = alpha t^2 / 2 + beta t + gamma.
  [[nodiscard]] const Eigen::Vector3d& alpha() const { return alpha_; }
  [[nodiscard]] const Eigen::Vector3d& beta() const { return beta_; }
  [[nodiscard]] const Eigen::Vector3d& gamma() const { return gamma_; }

  static constexpr double kGravity = kGravity_mps2;  // (m/s^2)

 private:
  Feasibility CheckSection(double f_min, double f_max, double w_max, double t1, double t2,
                           double min_dt) const;
  // per axis: acceleration range over [t1, t2]
  void AccelRange(int axis, double t1, double t2, double* a_min, double* a_max) const;
  // per axis: max of jerk^2 over [t1, t2]
  [[nodiscard]] double MaxJerkSquared(int axis, double t1, double t2) const;

  Eigen::Vector3d p0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d v0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d a0_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d alpha_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d beta_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d gamma_ = Eigen::Vector3d::Zero();
  double duration_s_ = 0.0;
};

}  // namespace asaa::core
