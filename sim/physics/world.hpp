#pragma once
// sim::World: the quadrotor (ODE), the collision world (Bullet) and the
// pedestrians, stepped together at the physics rate. Its state is truth:
// metrics, the renderer and videos read it; core/ never does.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/messages.hpp"
#include "core/vehicle.hpp"
#include "sim/physics/collision_world.hpp"
#include "core/module_timer.hpp"
#include "sim/physics/pedestrians.hpp"
#include "sim/physics/physics_params.hpp"
#include "sim/physics/quadrotor.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

/// One collision: a contact episode (enter to leave) with one other thing.
struct CollisionEvent {
  double t_s = 0.0;               // when the episode began (s)
  std::string kind;               // "static", "pedestrian", "ground"
  int other_id = 0;               // pedestrian id or object index (0 for the ground)
  double normal_speed_mps = 0.0;  // max relative approach speed along the normal (m/s)
  double penetration_m = 0.0;     // max penetration so far (m)
  bool severe = false;            // a crash (CrashParams)
  bool escalation = false;        // true: an episode already reported as not severe became
                                  // severe later (count it as a crash, not as a new collision)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // first contact point (m)
  // the encounter this episode belongs to: an encounter with one thing begins at
  // first contact and ends once the robot has been out of contact with it for
  // PhysicsParams::encounter_gap_s
  int encounter_id = 0;
  bool new_encounter = true;      // this episode began the encounter
};

class World {
 public:
  /// dt_s: the physics step (Schedule::dt_s).
  World(const WorldConfig& world, const PhysicsParams& physics, double dt_s, const core::VehicleParams& vehicle,
        std::uint64_t seed);
  ~World();
  World(const World&) = delete;
  World& operator=(const World&) = delete;

  /// Advances the pedestrians by dt_s (the loop calls it at rates.pedestrian_hz,
  /// before the step it applies to).
  void StepPedestrians(double dt_s);
  /// One physics step of dt_s: contacts and their penalty response and
  /// events, rotor lag and forces, dWorldStep.
  void Step(const core::RotorCommand& rotors, const core::HeadCommand& head);

  [[nodiscard]] double Time() const { return t_s_; }
  [[nodiscard]] const QuadState& Quad() const { return quad_.State(); }
  [[nodiscard]] const std::vector<PedestrianState>& Pedestrians() const { return peds_.States(); }
  /// Episodes begun since the last call, one event per episode. An event is
  /// released event_window_s after its episode began, or when it ends if
  /// sooner, with the maxima (speed, penetration, severity) over that window.
  /// An episode reported as not severe that turns severe later (tilt beyond
  /// the limit while still in contact) gives one more event with
  /// escalation = true: a crash, not another collision.
  std::vector<CollisionEvent> TakeNewEvents();
  /// True while any contact episode is open.
  [[nodiscard]] bool InContact() const { return !episodes_.empty(); }
  /// Distance (m) from the robot's shape to the nearest static object (ground excluded).
  [[nodiscard]] double ClearanceStatic() const;
  /// Distance (m) from the robot's shape to the nearest pedestrian.
  [[nodiscard]] double ClearancePedestrian() const;
  /// Hover at rest at p_WB with the given yaw (after a crash).
  void ResetQuad(const Eigen::Vector3d& p_WB, double yaw_rad);
  /// Same, moving at v_WB (tests, scripted starts).
  void ResetQuad(const Eigen::Vector3d& p_WB, double yaw_rad, const Eigen::Vector3d& v_WB);
  /// Yaw paradigms: hinge locked at 0.
  void SetHeadLocked(bool locked);
  /// Step() marks its pedestrians, collisions and physics on `timer` (may be null).
  void SetTimer(core::ModuleTimer* timer) { timer_ = timer; }

  [[nodiscard]] const WorldConfig& Config() const { return config_; }
  [[nodiscard]] const core::VehicleParams& Vehicle() const { return vehicle_; }
  [[nodiscard]] const PhysicsParams& Physics() const { return physics_; }
  [[nodiscard]] const CollisionWorld& Collision() const { return collision_; }
  [[nodiscard]] const sim::Pedestrians& PedestrianModel() const { return peds_; }
  [[nodiscard]] const Quadrotor& QuadModel() const { return quad_; }

 private:
  struct Episode {
    double last_contact_s = 0.0;
    CollisionEvent event;
    bool released = false;
    bool escalated = false;
  };
  void ProcessContacts();

  WorldConfig config_;
  PhysicsParams physics_;
  double dt_s_;  // the physics step (s)
  bool push_by_pedestrians_ = true;  // physics_.pedestrian_contact is kPush
  core::VehicleParams vehicle_;
  Quadrotor quad_;
  CollisionWorld collision_;
  sim::Pedestrians peds_;
  double t_s_ = 0.0;
  std::int64_t steps_ = 0;
  std::vector<ContactPoint> contacts_;
  std::map<std::pair<int, int>, Episode> episodes_;  // (kind, other_id)
  struct Encounter {
    int id = 0;
    double last_contact_s = 0.0;
  };
  std::map<std::pair<int, int>, Encounter> encounters_;  // open encounters, (kind, other_id)
  int encounters_begun_ = 0;
  std::vector<CollisionEvent> released_;
  mutable std::int64_t clearance_step_static_ = -1, clearance_step_ped_ = -1;
  mutable double clearance_static_ = 0.0, clearance_ped_ = 0.0;
  core::ModuleTimer* timer_ = nullptr;  // instrumentation only
};

}  // namespace asaa::sim
