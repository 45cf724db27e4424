#pragma once
// The robot's own calibration: airframe, rotors, head (servo) geometry.
// Shared by the flight controller (core/) and the physics model (sim/), since
// a real robot knows its own mass and geometry. Defaults: RotorS "iris".

#include <array>
#include <cmath>

#include <Eigen/Core>

#include "core/units.hpp"
#include "core/serialize.hpp"

namespace asaa::core {

struct VehicleParams {
  double mass_kg = 1.5;                       // total mass, head included (kg)
  Eigen::Vector3d inertia_kgm2{0.0347563, 0.0458929, 0.0977};  // diag, body (kg m^2)
  double k_thrust = 8.54858e-06;              // thrust = k_thrust w^2 (N s^2/rad^2)
  double k_moment = 0.016;                    // drag torque = k_moment thrust (m)
  double omega_max_rad_s = 838.0;             // rotor speed limit (rad/s)
  double tau_up_s = 0.0125;                   // motor time constant, spinning up (s)
  double tau_down_s = 0.025;                  // motor time constant, spinning down (s)
  double rotor_height_m = 0.023;              // rotor plane above the body origin (m)
  // rotor i at (x, y) in B, spinning counter-clockwise (+1) or clockwise (-1)
  // seen from above; a CCW rotor's drag torque on the body is -z.
  std::array<double, 4> rotor_x_m{0.13, -0.13, 0.13, -0.13};
  std::array<double, 4> rotor_y_m{-0.22, 0.20, 0.22, -0.20};
  std::array<double, 4> rotor_dir{1.0, 1.0, -1.0, -1.0};
  Eigen::Vector3d linear_drag{0.1, 0.1, 0.15};  // body drag F_B = -c v_B (N s/m)
  double head_mass_fraction = 0.033;          // head mass / total mass (-)
  double head_izz_fraction = 0.001;           // head I_zz / body I_zz (-)
  Eigen::Vector3d p_BH{0.0, 0.0, 0.06};       // hinge origin in B (m)
  Eigen::Vector3d p_HC{0.03, 0.0, 0.02};      // camera in the head frame (m)
  double head_torque_max_Nm = 0.5;            // servo torque limit (N m)

  [[nodiscard]] double HeadMass() const { return head_mass_fraction * mass_kg; }
  [[nodiscard]] double BodyMass() const { return mass_kg - HeadMass(); }
  [[nodiscard]] double HeadIzz() const { return head_izz_fraction * inertia_kgm2.z(); }
  [[nodiscard]] double HoverOmega(double g = kGravity_mps2) const;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("mass_kg", &mass_kg, Check().Positive());
    a->Visit("inertia_kgm2", &inertia_kgm2, Check().Positive());
    a->Visit("k_thrust", &k_thrust, Check().Positive());
    a->Visit("k_moment", &k_moment, Check().Positive());
    a->Visit("omega_max_rad_s", &omega_max_rad_s, Check().Positive());
    a->Visit("tau_up_s", &tau_up_s, Check().Positive());
    a->Visit("tau_down_s", &tau_down_s, Check().Positive());
    a->Visit("rotor_height_m", &rotor_height_m, Check().In(-0.5, 0.5));
    a->Visit("rotor_x_m", &rotor_x_m, Check().In(-2.0, 2.0));
    a->Visit("rotor_y_m", &rotor_y_m, Check().In(-2.0, 2.0));
    a->Visit("rotor_dir", &rotor_dir, Check().In(-1.0, 1.0));
    a->Visit("linear_drag", &linear_drag, Check().NonNegative());
    a->Visit("head_mass_fraction", &head_mass_fraction, Check().In(0.001, 0.5));
    a->Visit("head_izz_fraction", &head_izz_fraction, Check().In(1e-5, 0.5));
    a->Visit("p_BH", &p_BH, Check().In(-1.0, 1.0));
    a->Visit("p_HC", &p_HC, Check().In(-1.0, 1.0));
    a->Visit("head_torque_max_Nm", &head_torque_max_Nm, Check().Positive());
  }
};

inline double VehicleParams::HoverOmega(double g) const {
  return std::sqrt(mass_kg * g / (4.0 * k_thrust));
}

}  // namespace asaa::core
