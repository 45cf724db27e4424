#include "core/control/mixer.hpp"

#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace asaa::core {
namespace {

double FMax(const VehicleParams& v) { return v.k_thrust * v.omega_max_rad_s * v.omega_max_rad_s; }

// [T, tau] from rotor speeds by the physics (r_i x f_i plus drag torque),
// written independently of AllocationMatrix
Eigen::Vector4d Wrench(const std::array<double, 4>& w, const VehicleParams& v) {
  Eigen::Vector4d out = Eigen::Vector4d::Zero();
  for (int i = 0; i < 4; ++i) {
    const double f = v.k_thrust * w[i] * w[i];
    const Eigen::Vector3d r(v.rotor_x_m[i], v.rotor_y_m[i], v.rotor_height_m);
    const Eigen::Vector3d tau = r.cross(Eigen::Vector3d(0, 0, f)) +
                                Eigen::Vector3d(0, 0, -v.rotor_dir[i] * v.k_moment * f);
    out[0] += f;
    out.tail<3>() += tau;
  }
  return out;
}

TEST(Mixer, UnsaturatedMeetsTheDemandExactly) {
  VehicleParams v;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ut(10.0, 18.0), ur(-0.3, 0.3), uy(-0.05, 0.05);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector4d d(ut(rng), ur(rng), ur(rng), uy(rng));
    const MixerResult r = Mix(d, v);
    ASSERT_FALSE(r.saturated) << n;
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(r.achieved[i], d[i], 1e-9);
    const Eigen::Vector4d w = Wrench(r.omega_rad_s, v);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], d[i], 1e-9);
  }
}

TEST(Mixer, SignConventions) {
  VehicleParams v;
  const double T = 14.7;
  // +tau_x (left side up): left rotors (y > 0) faster
  MixerResult r = Mix(Eigen::Vector4d(T, 0.2, 0, 0), v);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      if (v.rotor_y_m[i] > 0 && v.rotor_y_m[k] < 0) {
        EXPECT_GT(r.omega_rad_s[i], r.omega_rad_s[k]);
      }
  // +tau_y (nose down): rear rotors (x < 0) faster
  r = Mix(Eigen::Vector4d(T, 0, 0.2, 0), v);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      if (v.rotor_x_m[i] < 0 && v.rotor_x_m[k] > 0) {
        EXPECT_GT(r.omega_rad_s[i], r.omega_rad_s[k]);
      }
  // +tau_z: clockwise rotors (dir -1) faster, their drag pushes the body +z
  r = Mix(Eigen::Vector4d(T, 0, 0, 0.05), v);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k)
      if (v.rotor_dir[i] < 0 && v.rotor_dir[k] > 0) {
        EXPECT_GT(r.omega_rad_s[i], r.omega_rad_s[k]);
      }
}

TEST(Mixer, SaturatedKeepsRollPitchBeforeYaw) {
  VehicleParams v;
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ut(0.6, 0.95), ur(-0.4, 0.4), uy(0.2, 0.5), us(0, 1);
  int yaw_cut = 0;
  for (int n = 0; n < 300; ++n) {
    const double yaw = (us(rng) < 0.5 ? -1 : 1) * uy(rng);
    const Eigen::Vector4d d(ut(rng) * 4.0 * FMax(v), ur(rng), ur(rng), yaw);
    const MixerResult r = Mix(d, v);
    // roll and pitch torques are met exactly (they fit after a thrust cut)
    EXPECT_NEAR(r.achieved[1], d[1], 1e-9) << n;
    EXPECT_NEAR(r.achieved[2], d[2], 1e-9) << n;
    // yaw has the same sign and is no larger; thrust never above the demand
    EXPECT_GE(r.achieved[3] * d[3], -1e-12);
    EXPECT_LE(std::abs(r.achieved[3]), std::abs(d[3]) + 1e-9);
    EXPECT_LE(r.achieved[0], d[0] + 1e-9);
    for (double w : r.omega_rad_s) {
      EXPECT_GE(w, 0.0);
      EXPECT_LE(w, v.omega_max_rad_s + 1e-9);
    }
    if (std::abs(r.achieved[3]) < std::abs(d[3]) - 1e-6) {
      ++yaw_cut;
      EXPECT_TRUE(r.saturated);
    }
    const Eigen::Vector4d w = Wrench(r.omega_rad_s, v);
    for (int i = 0; i < 4; ++i) EXPECT_NEAR(w[i], r.achieved[i], 1e-9);
  }
  EXPECT_GT(yaw_cut, 100);  // the scenario really saturates
}

TEST(Mixer, ExcessRollIsCutButKeepsItsSign) {
  VehicleParams v;
  const MixerResult r = Mix(Eigen::Vector4d(14.7, 3.0, 0.0, 0.0), v);
  EXPECT_TRUE(r.saturated);
  EXPECT_GT(r.achieved[1], 0.5);
  EXPECT_LT(r.achieved[1], 3.0);
  for (double w : r.omega_rad_s) EXPECT_LE(w, v.omega_max_rad_s + 1e-9);
}

}  // namespace
}  // namespace asaa::core
