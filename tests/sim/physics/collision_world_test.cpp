// The Bullet collision world: contact normals and depths, clearances, rays.
#include "sim/physics/collision_world.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace asaa::sim {
namespace {

WorldConfig OneBox() {
  WorldConfig w;
  w.name = "box";
  w.bounds.min = {-10, -10};
  w.bounds.max = {10, 10};
  ObjectConfig box;
  box.type = ObjectType::kBox;
  box.position = {3.0, 0.0, 1.0};  // faces at x = 2.5 and 3.5
  box.size = {1.0, 4.0, 2.0};
  w.objects.push_back(box);
  ObjectConfig pole;
  pole.type = ObjectType::kCylinder;
  pole.position = {0.0, 5.0, 1.5};
  pole.radius = 0.1;
  pole.height = 3.0;
  w.objects.push_back(pole);
  return w;
}

TEST(CollisionWorld, ClearanceIsTheExactShapeDistance) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  CollisionWorld cw(OneBox(), vehicle, physics);
  cw.SetRobotPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  // the front rotor discs reach x = 0.13 + rotor radius
  const double front = 0.13 + physics.rotor_radius_m;
  EXPECT_NEAR(cw.StaticClearance(), 2.5 - front, 5e-3);
  // the pole is nearer when the robot is beside it
  cw.SetRobotPose(Eigen::Vector3d(0, 4.0, 1), Eigen::Quaterniond::Identity());
  // the left front rotor (0.13, 0.22) is nearest
  EXPECT_NEAR(cw.StaticClearance(), std::hypot(0.13, 0.78) - 0.1 - physics.rotor_radius_m, 5e-3);
  // no pedestrians: a large value
  EXPECT_GT(cw.PedestrianClearance(), 100.0);
  PedestrianState p;
  p.id = 7;
  p.p_W = {0.0, -2.0};
  p.radius_m = 0.3;
  cw.SetPedestrians({p});
  cw.SetRobotPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  // the right front rotor (0.13, -0.22) is nearest
  EXPECT_NEAR(cw.PedestrianClearance(), std::hypot(0.13, 1.78) - 0.3 - physics.rotor_radius_m, 5e-3);
  EXPECT_GT(cw.RobotBoundingRadius(), 0.25);
  EXPECT_LT(cw.RobotBoundingRadius(), 0.40);
}

TEST(CollisionWorld, ContactsPushTheRobotOut) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  CollisionWorld cw(OneBox(), vehicle, physics);
  std::vector<ContactPoint> contacts;
  cw.SetRobotPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  cw.RobotContacts(&contacts);
  EXPECT_TRUE(contacts.empty());
  // resting 1 cm into the ground: normals +z, depth about 1 cm at the lowest part
  cw.SetRobotPose(Eigen::Vector3d(0, 0, 0.03), Eigen::Quaterniond::Identity());
  cw.RobotContacts(&contacts);
  ASSERT_FALSE(contacts.empty());
  for (const ContactPoint& c : contacts) {
    EXPECT_EQ(c.kind, ContactKind::kGround);
    EXPECT_NEAR(c.n_W.z(), 1.0, 1e-4);
    EXPECT_NEAR(c.penetration_m, 0.01, 2e-3);
  }
  // front rotors 2 cm into the box face: normals -x
  const double front = 0.13 + physics.rotor_radius_m;
  cw.SetRobotPose(Eigen::Vector3d(2.5 - front + 0.02, 0, 1), Eigen::Quaterniond::Identity());
  cw.RobotContacts(&contacts);
  ASSERT_FALSE(contacts.empty());
  for (const ContactPoint& c : contacts) {
    EXPECT_EQ(c.kind, ContactKind::kStatic);
    EXPECT_EQ(c.other_id, 0);
    EXPECT_NEAR(c.n_W.x(), -1.0, 1e-3);
    EXPECT_NEAR(c.penetration_m, 0.02, 2e-3);
    EXPECT_NEAR(c.p_W.x(), 2.5 + 0.02, 3e-3);  // the deepest point of the robot
  }
  EXPECT_EQ(cw.StaticClearance(), 0.0);
  // a pedestrian capsule around the robot
  PedestrianState p;
  p.id = 42;
  p.p_W = {0.0, 0.4};
  p.radius_m = 0.25;
  cw.SetPedestrians({p});
  cw.SetRobotPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
  cw.RobotContacts(&contacts);
  ASSERT_FALSE(contacts.empty());
  for (const ContactPoint& c : contacts) {
    EXPECT_EQ(c.kind, ContactKind::kPedestrian);
    EXPECT_EQ(c.other_id, 42);
    EXPECT_EQ(c.other_index, 0);
    EXPECT_LT(c.n_W.y(), -0.5);
  }
}

TEST(CollisionWorld, GroundContactBeginsAsSoonAsTheShapeEntersTheGround) {
  // lowered 0.5 mm at a time in several attitudes: the first step with a
  // ground contact is less than a step deep (none is missed high up)
  core::VehicleParams vehicle;
  PhysicsParams physics;
  CollisionWorld cw(OneBox(), vehicle, physics);
  std::vector<ContactPoint> contacts;
  const double step = 5e-4;
  for (const Eigen::Vector3d& axis_angle :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(0.3, 0, 0), Eigen::Vector3d(0, -0.5, 0.2),
        Eigen::Vector3d(1.2, 0.4, -0.7), Eigen::Vector3d(0, 3.0, 0)}) {
    const Eigen::Quaterniond q = axis_angle.norm() > 0
                                     ? Eigen::Quaterniond(Eigen::AngleAxisd(axis_angle.norm(), axis_angle.normalized()))
                                     : Eigen::Quaterniond::Identity();
    double first_depth = -1.0;
    for (double z = 0.5; z > -0.05; z -= step) {
      cw.SetRobotPose(Eigen::Vector3d(-3.0, -3.0, z), q);
      cw.RobotContacts(&contacts);
      if (contacts.empty()) continue;
      first_depth = 0.0;
      for (const ContactPoint& c : contacts) {
        EXPECT_EQ(c.kind, ContactKind::kGround);
        first_depth = std::max(first_depth, c.penetration_m);
      }
      break;
    }
    EXPECT_GE(first_depth, 0.0) << axis_angle.transpose();
    EXPECT_LT(first_depth, step + 1e-5) << axis_angle.transpose();
  }
}

TEST(CollisionWorld, RayHitsTheBox) {
  core::VehicleParams vehicle;
  PhysicsParams physics;
  CollisionWorld cw(OneBox(), vehicle, physics);
  EXPECT_NEAR(cw.RayCast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(10, 0, 1)), 2.5, 1e-3);
  EXPECT_LT(cw.RayCast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(-10, 0, 1)), 0.0);
  EXPECT_NEAR(cw.RayCast(Eigen::Vector3d(0, 0, 1), Eigen::Vector3d(0, 0, -1)), 1.0, 1e-3);
}

}  // namespace
}  // namespace asaa::sim
