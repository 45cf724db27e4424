#pragma once
// Walking pedestrians: the social force model of Helbing and Molnar (1995)
// with the body force of Helbing et al. (2000). A driving term towards the
// next waypoint, repulsion from other pedestrians and from the footprints of
// static objects. They never perceive the robot (paper Sec. V-A): their motion
// depends on the world and the seed only.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "sim/physics/physics_params.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

class Pedestrians {
 public:
  /// Counts are the groups' counts times density_scale (rounded). Initial
  /// positions are spread along each route so the world is populated at t = 0.
  Pedestrians(const WorldConfig& world, const PhysicsParams& physics, std::uint64_t seed);

  /// Advances every pedestrian by dt (all forces from the positions at the
  /// start of the step, so the result does not depend on the order).
  void Step(double dt);

  [[nodiscard]] const std::vector<PedestrianState>& States() const { return states_; }
  /// Desired speed of the pedestrian in slot i (m/s).
  [[nodiscard]] double DesiredSpeed(size_t i) const { return agents_[i].v0; }
  /// Group index of the pedestrian in slot i.
  [[nodiscard]] int Group(size_t i) const { return agents_[i].group; }
  /// How many pedestrians reached their goal region (and respawned).
  [[nodiscard]] int GoalsReached() const { return goals_reached_; }
  /// How many left the bounds (and respawned).
  [[nodiscard]] int LeftBounds() const { return left_bounds_; }

 private:
  struct Agent {
    int group = 0;
    double v0 = 1.0;                     // desired speed (m/s)
    std::vector<Eigen::Vector2d> route;  // jittered waypoints, then a point in the goal region
    size_t next = 0;                     // index into route
  };
  struct Footprint {
    bool box = true;
    Eigen::Vector2d c = Eigen::Vector2d::Zero();
    Eigen::Vector2d half = Eigen::Vector2d::Zero();  // box half extents (local)
    double cos_yaw = 1.0, sin_yaw = 0.0;
    double radius = 0.0;                             // cylinder
    double bound = 0.0;                              // radius of a circle holding it
  };

  void MakeRoute(size_t i);
  bool Spawn(size_t i, bool along_route);
  [[nodiscard]] bool Free(size_t i, const Eigen::Vector2d& p) const;
  /// Nearest point of a footprint to p.
  [[nodiscard]] static Eigen::Vector2d Nearest(const Footprint& f, const Eigen::Vector2d& p);
  [[nodiscard]] Eigen::Vector2d RandomIn(const RegionConfig& r);

  WorldConfig world_;
  PhysicsParams physics_;
  std::mt19937_64 rng_;
  std::vector<Footprint> footprints_;
  std::vector<Agent> agents_;
  std::vector<PedestrianState> states_;
  std::vector<bool> pending_respawn_;
  int next_id_ = 1;
  int goals_reached_ = 0;
  int left_bounds_ = 0;
};

}  // namespace asaa::sim
