// sim::World: contact episodes and their events, crashes, recovery after a
// brush, several worlds in one process, and the world files.
#include "sim/physics/world.hpp"

#include <cmath>
#include <string>
#include <thread>

#include <Eigen/Dense>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/config/yaml_config.hpp"
#include "core/units.hpp"

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;

// A minimal flight controller for the tests: level attitude, yaw 0, altitude
// hold; horizontal motion is left free so the robot coasts.
class LevelHold {
 public:
  LevelHold(const core::VehicleParams& v, double z_ref) : v_(v), z_ref_(z_ref) {
    for (int i = 0; i < 4; ++i) {
      M_(0, i) = 1.0;
      M_(1, i) = v.rotor_y_m[i];
      M_(2, i) = -v.rotor_x_m[i];
      M_(3, i) = -v.rotor_dir[i] * v.k_moment;
    }
    M_inv_ = M_.inverse();
  }
  core::RotorCommand operator()(const QuadState& s, double g) const {
    const Eigen::Matrix3d R = s.q_WB.toRotationMatrix();
    const Eigen::Matrix3d E = R - R.transpose();  // R_d = I
    const Eigen::Vector3d e_R(0.5 * E(2, 1), 0.5 * E(0, 2), 0.5 * E(1, 0));
    const Eigen::Vector3d tau =
        v_.inertia_kgm2.cwiseProduct(-100.0 * e_R - 20.0 * s.w_B);
    const double cos_tilt = std::max(0.5, R(2, 2));
    const double T = v_.mass_kg * (g + 4.0 * (z_ref_ - s.p_WB.z()) - 4.0 * s.v_WB.z()) / cos_tilt;
    const Eigen::Vector4d thrust = M_inv_ * Eigen::Vector4d(T, tau.x(), tau.y(), tau.z());
    core::RotorCommand c;
    for (int i = 0; i < 4; ++i) c.omega_rad_s[i] = std::sqrt(std::max(0.0, thrust[i]) / v_.k_thrust);
    return c;
  }

 private:
  core::VehicleParams v_;
  double z_ref_;
  Eigen::Matrix4d M_ = Eigen::Matrix4d::Zero();
  Eigen::Matrix4d M_inv_;
};

WorldConfig WallWorld() {
  WorldConfig w;
  w.name = "wall";
  w.bounds.min = {-10, -10};
  w.bounds.max = {10, 10};
  ObjectConfig box;
  box.type = ObjectType::kBox;
  box.position = {1.5, 0.0, 1.5};  // face at x = 1.0
  box.size = {1.0, 6.0, 3.0};
  w.objects.push_back(box);
  return w;
}

constexpr double kDt = 1e-3;  // the loop's default physics step (s)

// step k of a 1 kHz loop as ClosedLoop takes it: the pedestrians on their
// 100 Hz ticks (catching up on the 10 steps before), then the physics step
void LoopStep(World* w, int k, const core::RotorCommand& rotors, const core::HeadCommand& head) {
  if (k > 0 && k % 10 == 0) w->StepPedestrians(10 * 1e-3);
  w->Step(rotors, head);
}

double Tilt(const QuadState& s) {
  return std::acos(std::clamp((s.q_WB * Eigen::Vector3d::UnitZ()).z(), -1.0, 1.0));
}

struct FlyResult {
  std::vector<CollisionEvent> events;
  QuadState end;
  bool in_contact_at_end = true;
  double max_tilt = 0.0;
};

FlyResult FlyInto(const PhysicsParams& physics, double dt_s, double speed, double seconds) {
  core::VehicleParams vehicle;
  World world(WallWorld(), physics, dt_s, vehicle, 1);
  world.ResetQuad(Eigen::Vector3d(0.5, 0.0, 1.5), 0.0, Eigen::Vector3d(speed, 0, 0));
  LevelHold ctrl(vehicle, 1.5);
  FlyResult r;
  const int n = static_cast<int>(std::lround(seconds / dt_s));
  for (int k = 0; k < n; ++k) {
    world.Step(ctrl(world.Quad(), physics.gravity_mps2), core::HeadCommand{});
    for (const auto& e : world.TakeNewEvents()) r.events.push_back(e);
    r.max_tilt = std::max(r.max_tilt, Tilt(world.Quad()));
  }
  r.end = world.Quad();
  r.in_contact_at_end = world.InContact();
  return r;
}

class WorldAtRate : public ::testing::TestWithParam<double> {};

TEST_P(WorldAtRate, BrushIsOneCollisionNotACrashAndTheRobotRecovers) {
  const PhysicsParams physics;
  const FlyResult r = FlyInto(physics, 1.0 / GetParam(), 0.3, 4.0);
  ASSERT_EQ(r.events.size(), 1u);
  const CollisionEvent& e = r.events[0];
  EXPECT_EQ(e.kind, "static");
  EXPECT_EQ(e.other_id, 0);
  EXPECT_FALSE(e.severe);
  EXPECT_NEAR(e.normal_speed_mps, 0.3, 0.05);
  EXPECT_GT(e.penetration_m, 0.0);
  EXPECT_LT(e.penetration_m, 0.03);
  EXPECT_NEAR(e.p_W.x(), 1.0, 0.03);
  // recovered: out of contact, level, at altitude, moving away from the wall
  EXPECT_FALSE(r.in_contact_at_end);
  EXPECT_LT(Tilt(r.end), core::DegToRad(2.0));
  EXPECT_NEAR(r.end.p_WB.z(), 1.5, 0.05);
  EXPECT_LT(r.end.v_WB.x(), -0.02);
  EXPECT_LT(r.max_tilt, core::DegToRad(20.0));
}

TEST_P(WorldAtRate, ImpactAt3mpsIsACrash) {
  const PhysicsParams physics;
  const FlyResult r = FlyInto(physics, 1.0 / GetParam(), 3.0, 1.0);
  ASSERT_FALSE(r.events.empty());
  EXPECT_EQ(r.events[0].kind, "static");
  EXPECT_TRUE(r.events[0].severe);
  EXPECT_GT(r.events[0].normal_speed_mps, 2.5);
}

TEST_P(WorldAtRate, GroundHitsAtSpeedAreCrashesSoftLandingsAreNot) {
  const PhysicsParams physics;
  const double dt_s = 1.0 / GetParam();
  core::VehicleParams vehicle;
  for (const double v : {0.4, 3.0}) {
    World world(WallWorld(), physics, dt_s, vehicle, 1);
    world.ResetQuad(Eigen::Vector3d(-2.0, 0.0, 0.3), 0.0, Eigen::Vector3d(0, 0, -v));
    core::RotorCommand hover;
    hover.omega_rad_s.fill(vehicle.HoverOmega(physics.gravity_mps2));
    std::vector<CollisionEvent> events;
    const int n = static_cast<int>(std::lround(1.0 / dt_s));
    for (int k = 0; k < n; ++k) {
      world.Step(hover, core::HeadCommand{});
      for (const auto& e : world.TakeNewEvents()) events.push_back(e);
    }
    ASSERT_FALSE(events.empty()) << v;
    EXPECT_EQ(events[0].kind, "ground");
    EXPECT_EQ(events[0].severe, v > physics.crash.ground_speed_mps) << v;
  }
}

INSTANTIATE_TEST_SUITE_P(Rates, WorldAtRate, ::testing::Values(500.0, 1000.0, 2000.0));

TEST(World, EpisodeCountDoesNotDependOnThePhysicsRate) {
  // a brush, a pause, a second brush: two episodes at every rate
  for (const double hz : {500.0, 2000.0}) {
    const PhysicsParams physics;
    const double dt_s = 1.0 / hz;
    core::VehicleParams vehicle;
    World world(WallWorld(), physics, dt_s, vehicle, 1);
    LevelHold ctrl(vehicle, 1.5);
    int events = 0;
    for (int pass = 0; pass < 2; ++pass) {
      world.ResetQuad(Eigen::Vector3d(0.6, 0.0, 1.5), 0.0, Eigen::Vector3d(0.25, 0, 0));
      const int n = static_cast<int>(std::lround(2.0 / dt_s));
      for (int k = 0; k < n; ++k) {
        world.Step(ctrl(world.Quad(), physics.gravity_mps2), core::HeadCommand{});
        events += static_cast<int>(world.TakeNewEvents().size());
      }
    }
    EXPECT_EQ(events, 2) << hz;
  }
}

// one walker at 1 m/s along y = 0 from x = -4 to x = 6, through the robot at x = 1
WorldConfig CrossingWorld() {
  WorldConfig w;
  w.name = "crossing";
  w.bounds.min = {-10, -10};
  w.bounds.max = {10, 10};
  PedestrianGroupConfig g;
  g.count = 1;
  g.speed_min_mps = 1.0;
  g.speed_max_mps = 1.0;
  g.spawn.min = {-4.0, -0.01};
  g.spawn.max = {-3.9, 0.01};
  g.goal.min = {6.0, -0.01};
  g.goal.max = {6.1, 0.01};
  g.waypoint_jitter_m = 0.0;
  w.pedestrian_groups.push_back(g);
  return w;
}

TEST(World, APedestrianWalkingIntoTheRobotIsAPedestrianCollision) {
  const WorldConfig w = CrossingWorld();
  PhysicsParams physics;
  core::VehicleParams vehicle;
  World world(w, physics, kDt, vehicle, 3);
  ASSERT_EQ(world.Pedestrians().size(), 1u);
  const double y0 = world.Pedestrians()[0].p_W.y();
  const int ped_id = world.Pedestrians()[0].id;
  world.ResetQuad(Eigen::Vector3d(1.0, y0, 1.2), 0.0);
  LevelHold ctrl(vehicle, 1.2);
  std::vector<CollisionEvent> events;
  double min_clearance = 1e9;
  for (int k = 0; k < 8000; ++k) {
    LoopStep(&world, k, ctrl(world.Quad(), physics.gravity_mps2), core::HeadCommand{});
    for (const auto& e : world.TakeNewEvents()) events.push_back(e);
    min_clearance = std::min(min_clearance, world.ClearancePedestrian());
  }
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events[0].kind, "pedestrian");
  EXPECT_EQ(events[0].other_id, ped_id);
  EXPECT_GT(events[0].normal_speed_mps, 0.5);
  EXPECT_EQ(min_clearance, 0.0);
  EXPECT_GT(world.ClearanceStatic(), 100.0);  // nothing static but the ground
}

// physics.pedestrian_contact: "push" moves the robot a walker runs into;
// "count_only" counts the same contact and leaves the robot where it hovers
TEST(World, ACountOnlyPedestrianContactIsCountedAndDoesNotPush) {
  const WorldConfig w = CrossingWorld();
  core::VehicleParams vehicle;
  for (const PedestrianContact mode : {PedestrianContact::kPush, PedestrianContact::kCountOnly}) {
    const std::string name = NameOf(mode);
    PhysicsParams physics;
    physics.pedestrian_contact = mode;
    World world(w, physics, kDt, vehicle, 3);
    const double y0 = world.Pedestrians()[0].p_W.y();
    world.ResetQuad(Eigen::Vector3d(1.0, y0, 1.2), 0.0);
    LevelHold ctrl(vehicle, 1.2);
    int events = 0;
    double moved = 0.0;
    for (int k = 0; k < 8000; ++k) {
      LoopStep(&world, k, ctrl(world.Quad(), physics.gravity_mps2), core::HeadCommand{});
      events += static_cast<int>(world.TakeNewEvents().size());
      moved = std::max(moved, (world.Quad().p_WB.head<2>() - Eigen::Vector2d(1.0, y0)).norm());
    }
    EXPECT_GE(events, 1) << name;
    if (mode == PedestrianContact::kPush) {
      EXPECT_GT(moved, 0.2) << name;
    } else {
      EXPECT_LT(moved, 0.01) << name;
    }
  }
}

std::vector<double> Trace(std::uint64_t seed) {
  WorldConfig w = WallWorld();
  PedestrianGroupConfig g;
  g.count = 8;
  g.spawn.min = {-8, -8};
  g.spawn.max = {-6, 8};
  g.goal.min = {6, -8};
  g.goal.max = {8, 8};
  w.pedestrian_groups.push_back(g);
  PhysicsParams physics;
  core::VehicleParams vehicle;
  World world(w, physics, kDt, vehicle, seed);
  world.ResetQuad(Eigen::Vector3d(0.3, 0, 1.5), 0.0, Eigen::Vector3d(0.5, 0.1, 0));
  LevelHold ctrl(vehicle, 1.5);
  std::vector<double> out;
  for (int k = 0; k < 3000; ++k) {
    LoopStep(&world, k, ctrl(world.Quad(), physics.gravity_mps2), core::HeadCommand{0.5});
    out.push_back(world.Quad().p_WB.x());
    out.push_back(world.Quad().head_angle_rad);
    out.push_back(world.Pedestrians()[3].p_W.x());
  }
  return out;
}

TEST(World, SeveralWorldsInOneProcessAndThreadsAreDeterministic) {
  const std::vector<double> a = Trace(5);
  std::vector<double> b, c;
  std::thread t1([&b] { b = Trace(5); });
  std::thread t2([&c] { c = Trace(6); });
  t1.join();
  t2.join();
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(World, TippingOverOnTheGroundEscalatesToACrash) {
  PhysicsParams physics;
  core::VehicleParams vehicle;
  World world(WallWorld(), physics, kDt, vehicle, 1);
  world.ResetQuad(Eigen::Vector3d(-3.0, 0.0, 0.1), 0.0, Eigen::Vector3d(0, 0, -0.3));
  std::vector<CollisionEvent> events;
  core::RotorCommand off;
  for (int k = 0; k < 1000; ++k) {  // a soft landing, rotors off
    world.Step(off, core::HeadCommand{});
    for (const auto& e : world.TakeNewEvents()) events.push_back(e);
  }
  ASSERT_EQ(events.size(), 1u);
  EXPECT_EQ(events[0].kind, "ground");
  EXPECT_FALSE(events[0].severe);
  EXPECT_FALSE(events[0].escalation);
  // the rotors on the right side at full speed: the robot rolls over on the ground
  core::RotorCommand tip;
  for (int i = 0; i < 4; ++i) tip.omega_rad_s[i] = vehicle.rotor_y_m[i] < 0 ? vehicle.omega_max_rad_s : 0.0;
  for (int k = 0; k < 400; ++k) {
    world.Step(tip, core::HeadCommand{});
    for (const auto& e : world.TakeNewEvents()) events.push_back(e);
    if (Tilt(world.Quad()) > core::DegToRad(80.0)) tip = off;
  }
  ASSERT_GE(events.size(), 2u);
  EXPECT_EQ(events[1].kind, "ground");
  EXPECT_TRUE(events[1].severe);
  EXPECT_TRUE(events[1].escalation);
  EXPECT_EQ(events[1].t_s, events[0].t_s);
}

TEST(World, TheCrowdDoesNotDependOnTheRobot) {
  const auto street = config::LoadYamlFile<WorldConfig>(std::string(ASAA_SOURCE_DIR) + "/worlds/street.yaml");
  PhysicsParams physics;
  core::VehicleParams vehicle;
  World a(street, physics, kDt, vehicle, 9);
  World b(street, physics, kDt, vehicle, 9);
  a.ResetQuad(Eigen::Vector3d(2.0, 0.0, 1.2), 0.0);
  b.ResetQuad(Eigen::Vector3d(10.0, 0.0, 1.0), 0.0, Eigen::Vector3d(2.0, 0.0, 0.0));
  LevelHold ctrl_a(vehicle, 1.2), ctrl_b(vehicle, 1.0);
  int contacts_b = 0;
  for (int k = 0; k < 10000; ++k) {
    LoopStep(&a, k, ctrl_a(a.Quad(), physics.gravity_mps2), core::HeadCommand{});
    LoopStep(&b, k, ctrl_b(b.Quad(), physics.gravity_mps2), core::HeadCommand{1.0});
    contacts_b += b.InContact() ? 1 : 0;
  }
  ASSERT_EQ(a.Pedestrians().size(), 30u);
  ASSERT_EQ(a.Pedestrians().size(), b.Pedestrians().size());
  for (size_t i = 0; i < a.Pedestrians().size(); ++i) {
    EXPECT_EQ(a.Pedestrians()[i].id, b.Pedestrians()[i].id);
    EXPECT_EQ(a.Pedestrians()[i].p_W, b.Pedestrians()[i].p_W);
    EXPECT_EQ(a.Pedestrians()[i].v_W, b.Pedestrians()[i].v_W);
  }
  EXPECT_GT(contacts_b, 0);  // robot b did run into things
}

TEST(WorldFiles, BothWorldsLoad) {
  for (const char* f : {"worlds/street.yaml", "worlds/arena.yaml"}) {
    const auto w = config::LoadYamlFile<WorldConfig>(std::string(ASAA_SOURCE_DIR) + "/" + f);
    EXPECT_FALSE(w.name.empty()) << f;
    EXPECT_FALSE(w.objects.empty()) << f;
    EXPECT_FALSE(w.pedestrian_groups.empty()) << f;
    PhysicsParams physics;
    World world(w, physics, kDt, core::VehicleParams{}, 1);
    EXPECT_GT(world.Pedestrians().size(), 0u) << f;
  }
}

TEST(WorldFiles, StreetEndsAreFreeForStartAndGoal) {
  const auto w = config::LoadYamlFile<WorldConfig>(std::string(ASAA_SOURCE_DIR) + "/worlds/street.yaml");
  PhysicsParams physics;
  core::VehicleParams vehicle;
  CollisionWorld cw(w, vehicle, physics);
  // the middle lane (|y| < 2) of the first and last 3 m holds no static object
  for (const double x : {0.5, 1.5, 2.5, 47.5, 48.5, 49.5}) {
    for (const double y : {-1.5, 0.0, 1.5}) {
      cw.SetRobotPose(Eigen::Vector3d(x, y, 1.5), Eigen::Quaterniond::Identity());
      EXPECT_GT(cw.StaticClearance(), 0.5) << x << " " << y;
    }
  }
  int pedestrians = 0;
  for (const auto& g : w.pedestrian_groups) pedestrians += g.count;
  EXPECT_EQ(pedestrians, 30);
}

TEST(WorldFiles, ATypoFailsWithFileLineKey) {
  const std::string text =
      "name: bad\n"
      "bounds: {min: [0, 0], max: [10, 10]}\n"
      "objects:\n"
      "  - type: box\n"
      "    position: [1, 1, 1]\n"
      "    sise: [1, 1, 1]\n";
  try {
    config::LoadYamlString<WorldConfig>(text, "bad_world.yaml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("bad_world.yaml:6:"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("sise"));
  }
  const std::string bad_value =
      "name: bad\n"
      "bounds: {min: [0, 0], max: [10, 10]}\n"
      "density_scale: -2\n";
  try {
    config::LoadYamlString<WorldConfig>(bad_value, "bad_value.yaml");
    FAIL() << "no error";
  } catch (const config::ConfigError& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("bad_value.yaml:3:"));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("density_scale"));
  }
}

}  // namespace
}  // namespace asaa::sim
