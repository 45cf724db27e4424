#pragma once
// The world's geometry in Bullet: static objects and the ground, pedestrians
// as kinematic capsules, and the quadrotor's collision shape (arms, rotor
// discs, centre body and head). Answers contacts of the robot, clearances
// (exact convex distances by GJK) and rays.

#include <memory>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/vehicle.hpp"
#include "sim/physics/physics_params.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

enum class ContactKind { kStatic = 0, kPedestrian = 1, kGround = 2 };

/// One contact point between the robot and something else.
struct ContactPoint {
  ContactKind kind = ContactKind::kStatic;
  int other_id = 0;                                  // object index, pedestrian id, 0 for ground
  int other_index = 0;                               // object index or pedestrian slot
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();     // point on the robot (m)
  Eigen::Vector3d n_W = Eigen::Vector3d::UnitZ();    // unit normal pushing the robot out
  double penetration_m = 0.0;                        // >= 0
};

class CollisionWorld {
 public:
  CollisionWorld(const WorldConfig& world, const core::VehicleParams& vehicle,
                 const PhysicsParams& physics);
  ~CollisionWorld();
  CollisionWorld(const CollisionWorld&) = delete;
  CollisionWorld& operator=(const CollisionWorld&) = delete;

  /// Moves the robot's shape (body pose; the head is part of the shape).
  void SetRobotPose(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB);
  /// Moves the pedestrian capsules (one per slot; the slot count is fixed at
  /// the first call).
  void SetPedestrians(const std::vector<PedestrianState>& peds);

  /// All current contact points of the robot (penetrating only).
  void RobotContacts(std::vector<ContactPoint>* out) const;
  /// Distance (m, >= 0) from the robot's shape to the nearest static object
  /// (ground excluded); a large value when there is none.
  [[nodiscard]] double StaticClearance() const;
  /// Same for the pedestrians.
  [[nodiscard]] double PedestrianClearance() const;
  /// Distance along the ray to the first hit, or a negative value when none.
  [[nodiscard]] double RayCast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const;

  /// Radius of a sphere about the body origin that holds the robot's shape (m).
  [[nodiscard]] double RobotBoundingRadius() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace asaa::sim
