#pragma once
// The quadrotor and its servo head as ODE rigid bodies: four rotors with
// first-order motor lag (forces and drag torques at the arms), linear drag,
// gravity, and a head on a vertical hinge driven by ODE's angular motor under
// a torque limit, so the head's acceleration pushes back on the body (eq:moment).

#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/vehicle.hpp"
#include "sim/physics/physics_params.hpp"
#include "sim/physics/world_state.hpp"

// opaque ODE handles (ode/common.h), so users need not include ODE
struct dxWorld;
struct dxBody;
struct dxJoint;
struct dxThreadingImplementation;

namespace asaa::sim {

class Quadrotor {
 public:
  /// dt_s: the physics step (Schedule::dt_s), over which the motor lag gains hold.
  Quadrotor(const core::VehicleParams& vehicle, const PhysicsParams& physics, double dt_s);
  ~Quadrotor();
  Quadrotor(const Quadrotor&) = delete;
  Quadrotor& operator=(const Quadrotor&) = delete;

  /// Rotor lag over dt, rotor forces and drag torques, body drag, head motor
  /// setpoint; accumulates forces on the bodies (call before Integrate).
  void ApplyCommands(const core::RotorCommand& rotors, const core::HeadCommand& head, double dt);
  /// An external force (W) at a point (W) on the main body, for this step.
  void AddForceAtPoint(const Eigen::Vector3d& F_W, const Eigen::Vector3d& p_W);
  /// One dWorldStep of dt; refreshes State().
  void Integrate(double dt);

  /// Hover at p_WB with the given yaw, head at hinge angle 0, moving at v_WB
  /// (default at rest), rotors at the hover speed.
  void Reset(const Eigen::Vector3d& p_WB, double yaw_rad,
             const Eigen::Vector3d& v_WB = Eigen::Vector3d::Zero());
  /// Yaw paradigms: the hinge is held at 0 (stops) and the motor is ignored.
  void SetHeadLocked(bool locked);
  [[nodiscard]] bool HeadLocked() const { return head_locked_; }

  [[nodiscard]] const QuadState& State() const { return state_; }
  /// Velocity (W) of a point (W) fixed to the main body.
  [[nodiscard]] Eigen::Vector3d PointVelocity(const Eigen::Vector3d& p_W) const;
  /// Torque (W) the hinge applied to the main body in the last step.
  [[nodiscard]] Eigen::Vector3d HingeTorqueOnBody() const;
  [[nodiscard]] const core::VehicleParams& Vehicle() const { return vehicle_; }

 private:
  void RefreshState();

  core::VehicleParams vehicle_;
  PhysicsParams physics_;
  double dt_s_;                         // the physics step (s)
  double lag_gain_up_, lag_gain_down_;  // motor lag gains over dt_s_ (-)
  dxWorld* world_ = nullptr;
  dxThreadingImplementation* threading_ = nullptr;
  dxBody* body_ = nullptr;
  dxBody* head_ = nullptr;
  dxJoint* hinge_ = nullptr;
  void* feedback_ = nullptr;  // dJointFeedback of the hinge
  bool head_locked_ = false;
  std::array<double, 4> omega_{0.0, 0.0, 0.0, 0.0};
  QuadState state_;
};

}  // namespace asaa::sim
