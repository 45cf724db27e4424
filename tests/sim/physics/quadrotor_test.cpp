// The ODE quadrotor: hover speed, motor lag, and the head's reaction torque (eq:moment).
#include "sim/physics/quadrotor.hpp"
#include "core/units.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace asaa::sim {
namespace {

constexpr double kDt = 1e-3;  // the loop's default physics step (s)

using ::asaa::core::kPi;

core::RotorCommand All(double w) {
  core::RotorCommand c;
  c.omega_rad_s = {w, w, w, w};
  return c;
}

double Yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
  return std::atan2(x.y(), x.x());
}

TEST(Quadrotor, HoverSpeedHoldsAltitude) {
  // an altitude-hold loop finds the rotor speed that holds altitude, with ODE in the loop
  core::VehicleParams vehicle;
  PhysicsParams physics;
  Quadrotor quad(vehicle, physics, kDt);
  quad.Reset(Eigen::Vector3d(0, 0, 2), 0.0);
  const double dt = kDt;
  double w = 0.0;
  double integral = 0.0;
  double w_avg = 0.0;
  int n_avg = 0;
  for (int k = 0; k < 20000; ++k) {
    const double ez = 2.0 - quad.State().p_WB.z();
    const double evz = -quad.State().v_WB.z();
    integral += ez * dt;
    w = 0.97 * vehicle.HoverOmega() + 100.0 * ez + 80.0 * evz + 50.0 * integral;  // feed-forward deliberately off
    quad.ApplyCommands(All(w), core::HeadCommand{}, dt);
    quad.Integrate(dt);
    if (k >= 15000) {
      w_avg += quad.State().rotor_omega_rad_s[0];
      ++n_avg;
    }
  }
  w_avg /= n_avg;
  const double expected = std::sqrt(vehicle.mass_kg * physics.gravity_mps2 / (4.0 * vehicle.k_thrust));
  EXPECT_NEAR(w_avg / expected, 1.0, 1e-3);
  EXPECT_NEAR(quad.State().p_WB.z(), 2.0, 1e-3);
  EXPECT_LT(quad.State().v_WB.norm(), 1e-3);
  // at exactly that speed from rest, the robot stays put
  quad.Reset(Eigen::Vector3d(1, 2, 3), 0.3);
  for (int k = 0; k < 2000; ++k) {
    quad.ApplyCommands(All(expected), core::HeadCommand{}, dt);
    quad.Integrate(dt);
  }
  EXPECT_LT((quad.State().p_WB - Eigen::Vector3d(1, 2, 3)).norm(), 1e-6);
}

TEST(Quadrotor, ThrustStepFollowsMotorTimeConstants) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  Quadrotor quad(vehicle, physics, kDt);
  quad.Reset(Eigen::Vector3d(0, 0, 50), 0.0);
  const double dt = kDt;
  const double w0 = quad.State().rotor_omega_rad_s[0];
  const double w1 = 800.0;
  // spin up: after tau_up, 1 - 1/e of the step
  const int n_up = static_cast<int>(std::lround(vehicle.tau_up_s / dt));
  for (int k = 0; k < n_up; ++k) {
    quad.ApplyCommands(All(w1), core::HeadCommand{}, dt);
    quad.Integrate(dt);
  }
  const double frac_up = (quad.State().rotor_omega_rad_s[0] - w0) / (w1 - w0);
  EXPECT_NEAR(frac_up, 1.0 - std::exp(-n_up * dt / vehicle.tau_up_s), 1e-9);
  for (int k = 0; k < 500; ++k) {
    quad.ApplyCommands(All(w1), core::HeadCommand{}, dt);
    quad.Integrate(dt);
  }
  EXPECT_NEAR(quad.State().rotor_omega_rad_s[0], w1, 1e-6);
  // spin down is slower: after tau_down, 1 - 1/e of the way down
  const double w2 = 300.0;
  const int n_down = static_cast<int>(std::lround(vehicle.tau_down_s / dt));
  for (int k = 0; k < n_down; ++k) {
    quad.ApplyCommands(All(w2), core::HeadCommand{}, dt);
    quad.Integrate(dt);
  }
  const double frac_down = (w1 - quad.State().rotor_omega_rad_s[0]) / (w1 - w2);
  EXPECT_NEAR(frac_down, 1.0 - std::exp(-n_down * dt / vehicle.tau_down_s), 1e-9);
  // saturation
  for (int k = 0; k < 500; ++k) {
    quad.ApplyCommands(All(5000.0), core::HeadCommand{}, dt);
    quad.Integrate(dt);
  }
  EXPECT_LE(quad.State().rotor_omega_rad_s[0], vehicle.omega_max_rad_s);
  EXPECT_NEAR(quad.State().rotor_omega_rad_s[0], vehicle.omega_max_rad_s, 1e-6);
}

TEST(Quadrotor, RotorDragTorqueYawsTheBody) {
  // CCW rotors (dir +1) faster: the body yaws clockwise (negative)
  core::VehicleParams vehicle;
  PhysicsParams physics;
  Quadrotor quad(vehicle, physics, kDt);
  quad.Reset(Eigen::Vector3d(0, 0, 50), 0.0);
  const double h = vehicle.HoverOmega();
  core::RotorCommand c;
  for (int i = 0; i < 4; ++i) c.omega_rad_s[i] = vehicle.rotor_dir[i] > 0 ? h * 1.05 : h * 0.95;
  for (int k = 0; k < 200; ++k) {
    quad.ApplyCommands(c, core::HeadCommand{}, kDt);
    quad.Integrate(kDt);
  }
  EXPECT_LT(quad.State().w_B.z(), -0.01);
  // (the iris arms are not symmetric in y, so a little roll appears too)
  EXPECT_GT(std::abs(quad.State().w_B.z()), 5.0 * std::abs(quad.State().w_B.y()));
}

TEST(Quadrotor, HeadReactionMatchesEqMoment) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  Quadrotor quad(vehicle, physics, kDt);
  quad.Reset(Eigen::Vector3d(0, 0, 50), 0.0);
  const double dt = kDt;
  const double w = vehicle.HoverOmega(physics.gravity_mps2);
  const double izz_b = vehicle.inertia_kgm2.z();
  const double izz_h = vehicle.HeadIzz();
  // swing: accelerate to 1.2 rad/s, hold, stop; compare the body's yaw
  // acceleration with the head's over every step of the swing (eq:moment:
  // xi_dd I^h_zz = -psi_dd I_zz, the reaction), and the hinge torque with I_zz psi_dd
  double prev_wb = 0.0, prev_wh = 0.0;
  double sum_err = 0.0, sum_ref = 0.0, sum_terr = 0.0;
  double max_head = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * dt;
    const double rate = t < 1.3 ? 1.2 : 0.0;  // 1.3 s at 1.2 rad/s: about 90 deg
    quad.ApplyCommands(All(w), core::HeadCommand{rate}, dt);
    quad.Integrate(dt);
    const double wb = (quad.State().q_WB * quad.State().w_B).z();
    const double wh = quad.State().w_WH.z();
    const double body_dd = (wb - prev_wb) / dt;
    const double head_dd = (wh - prev_wh) / dt;
    sum_err += std::abs(izz_b * body_dd + izz_h * head_dd);
    sum_ref += std::abs(izz_h * head_dd);
    sum_terr += std::abs(quad.HingeTorqueOnBody().z() - izz_b * body_dd);
    prev_wb = wb;
    prev_wh = wh;
    max_head = std::max(max_head, quad.State().head_angle_rad);
  }
  ASSERT_GT(sum_ref, 0.0);
  EXPECT_LT(sum_err / sum_ref, 0.02);
  EXPECT_LT(sum_terr / sum_ref, 0.02);
  // the head moved about 90 deg (positive hinge angle: head yaws left of the body)
  EXPECT_NEAR(quad.State().head_angle_rad, 1.2 * 1.3, 0.05);
  EXPECT_GT(Yaw(quad.State().q_WH) - Yaw(quad.State().q_WB), 1.5);
  // and the body's yaw moved by less than 1 deg, the other way
  const double yaw_b = Yaw(quad.State().q_WB);
  EXPECT_LT(std::abs(yaw_b), core::DegToRad(1.0));
  EXPECT_LT(yaw_b, 0.0);
  EXPECT_NEAR(yaw_b, -izz_h / (izz_b + izz_h) * quad.State().head_angle_rad, 2e-4);
}

TEST(Quadrotor, LockedHeadStaysAtZero) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  Quadrotor quad(vehicle, physics, kDt);
  quad.Reset(Eigen::Vector3d(0, 0, 50), 0.0);
  quad.SetHeadLocked(true);
  core::RotorCommand c = All(vehicle.HoverOmega());
  c.omega_rad_s[0] *= 1.05;
  c.omega_rad_s[1] *= 1.05;
  for (int k = 0; k < 1000; ++k) {
    quad.ApplyCommands(c, core::HeadCommand{1.0}, kDt);
    quad.Integrate(kDt);
  }
  EXPECT_NEAR(quad.State().head_angle_rad, 0.0, 1e-3);
  EXPECT_GT(std::abs((quad.State().q_WB * quad.State().w_B).z()), 0.1);
}

}  // namespace
}  // namespace asaa::sim
