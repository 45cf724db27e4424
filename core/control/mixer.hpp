#pragma once
// Control allocation for the quadrotor: collective thrust and body torques to
// rotor speeds, with PX4's airmode-off priorities under saturation.
//
// Conventions (core/vehicle.hpp): body B is FLU; rotor i at (x_i, y_i) in B
// with thrust f_i = k_thrust w_i^2 along +z_B. Then
//   thrust = sum f_i,  tau_x = sum y_i f_i,  tau_y = -sum x_i f_i,
//   tau_z  = -sum dir_i k_moment f_i   (a CCW rotor, dir = +1, pushes the body -z).
// Rotor heights do not enter (thrust is along z_B).

#include <array>

#include <Eigen/Core>

#include "core/vehicle.hpp"

namespace asaa::core {

struct MixerResult {
  std::array<double, 4> omega_rad_s{0.0, 0.0, 0.0, 0.0};  // rotor speed setpoints (rad/s)
  Eigen::Vector4d demanded = Eigen::Vector4d::Zero();  // [thrust N, tau_x, tau_y, tau_z N m]
  Eigen::Vector4d achieved = Eigen::Vector4d::Zero();  // the same, from the allocated rotor thrusts
  bool saturated = false;  // some rotor hit a limit, achieved != demanded
};

/// The 4x4 allocation matrix A: [thrust, tau] = A f (f: rotor thrusts, N).
Eigen::Matrix4d AllocationMatrix(const VehicleParams& v);

/// Allocate [thrust, tau_x, tau_y, tau_z] to the rotors, per-rotor thrust in
/// [0, k_thrust omega_max^2]. Under saturation (PX4 mix_airmode_disabled):
/// thrust is only ever reduced; roll and pitch torques are kept first, then
/// collective thrust; yaw is mixed last and cut to what is left.
MixerResult Mix(const Eigen::Vector4d& thrust_torque, const VehicleParams& v);

}  // namespace asaa::core
