#pragma once
// Parameters of the world's physics: integration step, contact response,
// crash thresholds and the pedestrians' social force model.

#include <array>
#include <string>

#include "core/serialize.hpp"

namespace asaa::sim {

/// PhysicsParams::pedestrian_contact (see there).
enum class PedestrianContact { kPush, kCountOnly };
constexpr std::array<const char*, 2> EnumNames(PedestrianContact) { return {"push", "count_only"}; }

/// When a contact counts as a crash (a severe collision, paper Sec. V-A).
struct CrashParams {
  double speed_mps = 2.0;         // relative normal speed at contact above this: severe (m/s)
  double tilt_deg = 60.0;         // body tilt beyond this while in contact: severe (deg)
  double ground_speed_mps = 1.5;  // hitting the ground faster than this: severe (m/s)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("speed_mps", &speed_mps, Check().Positive());
    a->Visit("tilt_deg", &tilt_deg, Check().In(1.0, 180.0));
    a->Visit("ground_speed_mps", &ground_speed_mps, Check().Positive());
  }
};

struct PhysicsParams {
  double gravity_mps2 = 9.81;           // (m/s^2)
  // penalty contact response on the robot
  double contact_stiffness_Npm = 2000.0;  // normal force per metre of penetration (N/m)
  double contact_damping_Nspm = 30.0;   // normal force per m/s of approach speed (N s/m)
  double contact_friction = 0.3;        // Coulomb coefficient (-)
  double contact_hysteresis_s = 0.05;   // contact absent this long ends an episode (s)
  // a pedestrian's contact: "push" applies the penalty response to the robot;
  // "count_only" detects and counts it (collisions, crashes) without a force,
  // as a kinematic Gazebo actor without a collision plugin would
  PedestrianContact pedestrian_contact = PedestrianContact::kPush;
  double encounter_gap_s = 1.0;         // out of contact with a thing this long ends the
                                        // encounter: one collision (s)
  double event_window_s = 0.1;          // an event is released this long after its
                                        // episode began (or when it ends) (s)
  double rotor_radius_m = 0.05;         // collision disc radius of each rotor (m); 0.59 m
                                        // tip to tip over the diagonal, 0.36 x 0.54 m footprint
  CrashParams crash;
  // social force model (Helbing & Molnar 1995; body force from Helbing et al. 2000),
  // forces per unit mass
  double ped_relaxation_s = 0.5;        // driving term relaxation time tau (s)
  double ped_repulsion_A_N = 2.0;       // pedestrian-pedestrian strength A (N/kg = m/s^2)
  double ped_repulsion_B_m = 0.3;       // pedestrian-pedestrian range B (m)
  double ped_anisotropy = 0.5;          // weight of interactions from behind, lambda (-)
  double ped_body_k = 1500.0;           // body compression per m of overlap (N/(kg m)), 1.2e5/80
  double ped_wall_A_N = 5.0;            // wall/obstacle strength (N/kg)
  double ped_wall_B_m = 0.2;            // wall/obstacle range (m)
  double ped_interaction_range_m = 4.0; // interactions ignored beyond this distance (m)
  double ped_speed_cap = 1.3;           // speed limited to this times the desired speed (-)
  double ped_waypoint_radius_m = 1.0;   // a waypoint within this is reached (m)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("gravity_mps2", &gravity_mps2, Check().In(0.0, 100.0));
    a->Visit("contact_stiffness_Npm", &contact_stiffness_Npm, Check().Positive());
    a->Visit("contact_damping_Nspm", &contact_damping_Nspm, Check().NonNegative());
    a->Visit("contact_friction", &contact_friction, Check().In(0.0, 5.0));
    a->Visit("contact_hysteresis_s", &contact_hysteresis_s, Check().In(0.0, 5.0));
    a->Visit("pedestrian_contact", &pedestrian_contact);
    a->Visit("encounter_gap_s", &encounter_gap_s, Check().In(0.0, 60.0));
    a->Visit("event_window_s", &event_window_s, Check().In(0.0, 5.0));
    a->Visit("rotor_radius_m", &rotor_radius_m, Check().In(0.01, 0.5));
    a->Visit("crash", &crash);
    a->Visit("ped_relaxation_s", &ped_relaxation_s, Check().Positive());
    a->Visit("ped_repulsion_A_N", &ped_repulsion_A_N, Check().NonNegative());
    a->Visit("ped_repulsion_B_m", &ped_repulsion_B_m, Check().Positive());
    a->Visit("ped_anisotropy", &ped_anisotropy, Check().In(0.0, 1.0));
    a->Visit("ped_body_k", &ped_body_k, Check().NonNegative());
    a->Visit("ped_wall_A_N", &ped_wall_A_N, Check().NonNegative());
    a->Visit("ped_wall_B_m", &ped_wall_B_m, Check().Positive());
    a->Visit("ped_interaction_range_m", &ped_interaction_range_m, Check().Positive());
    a->Visit("ped_speed_cap", &ped_speed_cap, Check().In(1.0, 5.0));
    a->Visit("ped_waypoint_radius_m", &ped_waypoint_radius_m, Check().Positive());
  }
};

}  // namespace asaa::sim
