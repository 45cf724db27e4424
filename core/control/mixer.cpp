#include "core/control/mixer.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

namespace asaa::core {

namespace {

using Vec4 = Eigen::Vector4d;

// the gain k that moves outputs along dir back into [lo, hi] as far as
// possible (PX4 compute_desaturation_gain)
double DesaturationGain(const Vec4& dir, const Vec4& out, double lo, double hi, bool* sat) {
  double k_min = 0.0, k_max = 0.0;
  for (int i = 0; i < 4; ++i) {
    if (std::abs(dir[i]) < 1e-12) continue;
    if (out[i] < lo) {
      const double k = (lo - out[i]) / dir[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
      *sat = true;
    }
    if (out[i] > hi) {
      const double k = (hi - out[i]) / dir[i];
      k_min = std::min(k_min, k);
      k_max = std::max(k_max, k);
      *sat = true;
    }
  }
  return k_min + k_max;
}

// PX4 minimize_saturation: shift along dir, then split a remaining overshoot
void MinimizeSaturation(const Vec4& dir, Vec4* out, double lo, double hi, bool reduce_only,
                        bool* sat) {
  const double k1 = DesaturationGain(dir, *out, lo, hi, sat);
  if (reduce_only && k1 > 0.0) return;
  *out += k1 * dir;
  const double k2 = 0.5 * DesaturationGain(dir, *out, lo, hi, sat);
  *out += k2 * dir;
}

}  // namespace

Eigen::Matrix4d AllocationMatrix(const VehicleParams& v) {
  Eigen::Matrix4d A;
  for (int i = 0; i < 4; ++i) {
    A(0, i) = 1.0;
    A(1, i) = v.rotor_y_m[i];
    A(2, i) = -v.rotor_x_m[i];
    A(3, i) = -v.rotor_dir[i] * v.k_moment;
  }
  return A;
}

MixerResult Mix(const Eigen::Vector4d& thrust_torque, const VehicleParams& v) {
  MixerResult r;
  r.demanded = thrust_torque;
  const Eigen::Matrix4d A = AllocationMatrix(v);
  const Eigen::Matrix4d M = A.inverse();  // rotor thrusts per unit of [T, tau]
  // work in normalised rotor thrust u = f / f_max in [0, 1], as PX4 does
  const double f_max = v.k_thrust * v.omega_max_rad_s * v.omega_max_rad_s;
  const Vec4 thrust_scale = M.col(0) / f_max;
  const Vec4 roll_scale = M.col(1) / f_max;
  const Vec4 pitch_scale = M.col(2) / f_max;
  const Vec4 yaw_scale = M.col(3) / f_max;
  const double T = thrust_torque[0], tx = thrust_torque[1], ty = thrust_torque[2],
               tz = thrust_torque[3];
  bool sat = false;

  // roll, pitch and thrust without yaw; reduce thrust only, then roll, then pitch
  Vec4 u = tx * roll_scale + ty * pitch_scale + T * thrust_scale;
  MinimizeSaturation(thrust_scale, &u, 0.0, 1.0, true, &sat);
  MinimizeSaturation(roll_scale, &u, 0.0, 1.0, false, &sat);
  MinimizeSaturation(pitch_scale, &u, 0.0, 1.0, false, &sat);

  // yaw last: cut yaw to unsaturate, then reduce thrust only. PX4 lets yaw
  // use up to 1.15 here and then lowers thrust, which can clip roll/pitch; we
  // keep [0, 1] so that roll and pitch are never traded for yaw
  u += tz * yaw_scale;
  MinimizeSaturation(yaw_scale, &u, 0.0, 1.0, false, &sat);
  MinimizeSaturation(thrust_scale, &u, 0.0, 1.0, true, &sat);

  // clip to the rotor range and report what the rotors deliver
  Vec4 f;
  for (int i = 0; i < 4; ++i) {
    const double ui = std::clamp(u[i], 0.0, 1.0);
    if (ui != u[i]) sat = true;
    f[i] = ui * f_max;
    r.omega_rad_s[i] = std::sqrt(f[i] / v.k_thrust);
  }
  r.achieved = A * f;
  const double tol = 1e-9 * std::max(1.0, thrust_torque.cwiseAbs().maxCoeff());
  r.saturated = sat || (r.achieved - r.demanded).cwiseAbs().maxCoeff() > tol;
  return r;
}

}  // namespace asaa::core
