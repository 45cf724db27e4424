// Collision encounters and their causes on the real engines: the robot's pose
// is scripted (set after every physics step), everything else is real: Bullet
// contacts, pedestrians, OSMesa depth, the robot's map and tracker.

#include <cmath>
#include <functional>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenarios/episode.hpp"
#include "sim/meters/encounter_meter.hpp"
#include "sim/loop.hpp"

namespace asaa {
namespace {

struct Pose {
  Eigen::Vector3d p_W;
  Eigen::Vector3d v_W;
};

sim::ObjectConfig Box(const std::string& name, const Eigen::Vector3d& centre, const Eigen::Vector3d& size) {
  sim::ObjectConfig o;
  o.type = sim::ObjectType::kBox;
  o.name = name;
  o.position = centre;
  o.size = size;
  return o;
}

sim::LoopSetup MakeSetup(const sim::WorldConfig& world) {
  const scenarios::LoadedScenario sc = scenarios::LoadScenario("scenarios/street.yaml");
  sim::LoopSetup s = scenarios::LoopSetupOf(sc, 2);
  s.world = world;
  s.robot.paradigm = "yaw_velocity";  // head locked: the camera looks along the body's x
  return s;
}

sim::WorldConfig EmptyWorld() {
  sim::WorldConfig w;
  w.name = "test";
  w.bounds.min = Eigen::Vector2d(-20, -20);
  w.bounds.max = Eigen::Vector2d(20, 20);
  return w;
}

// flies the scripted pose for duration_s, yaw 0; stop(t) may end it early
sim::RunMetrics Fly(const sim::LoopSetup& setup, double duration_s, const std::function<Pose(double)>& script,
                    const std::function<bool(const sim::ClosedLoop&)>& stop = {}) {
  sim::ClosedLoop loop(setup);
  const Pose p0 = script(0.0);
  loop.ResetRobot(p0.p_W, 0.0);
  loop.robot().SetGoal(p0.p_W + Eigen::Vector3d(20.0, 0.0, 0.0));
  sim::EncounterMeter meter(setup.world, loop.sensors().Intrinsics().HorizontalFov(),
                            setup.sensors.stereo.max_depth_m);
  while (loop.Time() < duration_s) {
    loop.Step();
    meter.OnStep(loop, loop.StepEvents());
    const Pose p = script(loop.Time());
    loop.world().ResetQuad(p.p_W, 0.0, p.v_W);
    if (stop && stop(loop)) break;
  }
  sim::RunMetrics m;
  meter.Finish(&m);
  return m;
}

// how far the robot moves from p0 along dir until its shape first touches static geometry (m)
double TouchDistance(const sim::LoopSetup& setup, const Eigen::Vector3d& p0, const Eigen::Vector3d& dir) {
  sim::World w(setup.world, setup.physics, 1.0 / setup.rates.physics_hz, setup.vehicle, 1);
  for (double s = 0.0; s < 5.0; s += 0.001) {
    w.ResetQuad(p0 + s * dir, 0.0);
    if (w.ClearanceStatic() <= 0.0) return s;
  }
  return std::nan("");
}

constexpr double kIntoSpeedMps = 0.8;

// flies from (0, 0, 1.2) along dir at kIntoSpeedMps until 1 cm into the first
// static contact, then holds there for 1 s
sim::RunMetrics FlyInto(const sim::LoopSetup& setup, const Eigen::Vector3d& dir) {
  const Eigen::Vector3d p0(0.0, 0.0, 1.2);
  const double s_touch = TouchDistance(setup, p0, dir);
  EXPECT_TRUE(std::isfinite(s_touch));
  const double s_end = s_touch + 0.01;
  const auto script = [&](double t) {
    const double s = std::min(kIntoSpeedMps * t, s_end);
    return Pose{p0 + s * dir, s < s_end ? Eigen::Vector3d(kIntoSpeedMps * dir) : Eigen::Vector3d::Zero()};
  };
  return Fly(setup, s_end / kIntoSpeedMps + 1.0, script);
}

TEST(CollisionCauses, AGrindingContactOfThreeSecondsIsOneCollisionOfSeveralContactEpisodes) {
  // a long wall on the right, seen by nobody (the camera looks along it): the
  // robot slides along it touching 0.4 s, off 0.2 s, five times
  sim::WorldConfig world = EmptyWorld();
  world.objects.push_back(Box("wall", {0.0, -1.1, 1.5}, {20.0, 0.2, 3.0}));
  const sim::LoopSetup setup = MakeSetup(world);
  const double y_touch = -TouchDistance(setup, Eigen::Vector3d(0.0, 0.0, 1.2), -Eigen::Vector3d::UnitY());
  ASSERT_TRUE(std::isfinite(y_touch));
  const auto script = [&](double t) {
    const double phase = std::fmod(t, 0.6);
    const bool touch = t > 0.5 && t < 3.5 && phase < 0.4;
    return Pose{Eigen::Vector3d(0.3 * t, touch ? y_touch - 0.01 : y_touch + 0.1, 1.2),
                Eigen::Vector3d(0.3, 0.0, 0.0)};
  };
  const sim::RunMetrics m = Fly(setup, 4.0, script);
  EXPECT_EQ(m.collisions, 1);
  EXPECT_EQ(m.crashes, 0);
  EXPECT_GE(m.contact_episodes, 4);
  ASSERT_EQ(m.collision_records.size(), 1u);
  EXPECT_EQ(m.collision_records[0].object, "wall");
  EXPECT_EQ(m.collision_records[0].contact_episodes, m.contact_episodes);
  // a gap longer than encounter_gap_s makes two
  sim::LoopSetup apart = setup;
  apart.physics.encounter_gap_s = 0.1;
  EXPECT_EQ(Fly(apart, 4.0, script).collisions, m.contact_episodes);
}

TEST(CollisionCauses, APedestrianWalkingThroughAHoveringRobotIsOneCollisionCausedByHover) {
  sim::WorldConfig world = EmptyWorld();
  sim::PedestrianGroupConfig g;
  g.name = "walker";
  g.count = 1;
  g.speed_min_mps = g.speed_max_mps = 1.0;
  g.spawn.min = Eigen::Vector2d(-4.0, -0.02);
  g.spawn.max = Eigen::Vector2d(-3.9, 0.02);
  g.goal.min = Eigen::Vector2d(3.9, -0.02);
  g.goal.max = Eigen::Vector2d(4.0, 0.02);
  world.pedestrian_groups.push_back(g);
  const sim::LoopSetup setup = MakeSetup(world);
  const Eigen::Vector3d p_robot(0.0, 0.0, 1.0);
  bool touched = false;
  const auto stop = [&](const sim::ClosedLoop& loop) {
    // one pass: stop once the walker that touched the robot is 2 m beyond it
    if (loop.world().Collision().PedestrianClearance() <= 0.0) touched = true;
    for (const sim::PedestrianState& p : loop.world().Pedestrians())
      if (touched && p.p_W.x() > 2.0) return true;
    return false;
  };
  const sim::RunMetrics m =
      Fly(setup, 20.0, [&](double) { return Pose{p_robot, Eigen::Vector3d::Zero()}; }, stop);
  ASSERT_TRUE(touched);
  EXPECT_EQ(m.collisions, 1);
  ASSERT_EQ(m.collision_records.size(), 1u);
  const sim::CollisionRecord& r = m.collision_records[0];
  EXPECT_EQ(r.kind, "pedestrian");
  EXPECT_EQ(r.cause, "hover");
  EXPECT_GT(r.object_closing_mps, 0.5);
  EXPECT_NEAR(r.robot_closing_mps, 0.0, 1e-3);
  EXPECT_EQ(m.CollisionsByCause("hover"), 1);
}

TEST(CollisionCauses, FlyingSidewaysIntoAWallNeverSeenIsUnseenStatic) {
  // a short wall 2.5 m to the right; the camera looks ahead (x), the robot flies right
  sim::WorldConfig world = EmptyWorld();
  world.objects.push_back(Box("side_wall", {0.0, -2.6, 1.5}, {2.0, 0.2, 3.0}));
  const sim::RunMetrics m = FlyInto(MakeSetup(world), -Eigen::Vector3d::UnitY());
  ASSERT_EQ(m.collisions, 1);
  const sim::CollisionRecord& r = m.collision_records[0];
  EXPECT_EQ(r.object, "side_wall");
  EXPECT_EQ(r.cause, "unseen_static");
  EXPECT_EQ(r.surface_in_map, 0);
  EXPECT_EQ(r.flight_dir_in_fov, 0);
  EXPECT_FALSE(r.object_in_fov_1s);
  EXPECT_NEAR(r.robot_closing_mps, kIntoSpeedMps, 0.05);
}

TEST(CollisionCauses, FlyingIntoAWallInViewIsMappedStatic) {
  // the same wall ahead: the camera maps it long before contact
  sim::WorldConfig world = EmptyWorld();
  world.objects.push_back(Box("front_wall", {2.6, 0.0, 1.5}, {0.2, 4.0, 3.0}));
  const sim::RunMetrics m = FlyInto(MakeSetup(world), Eigen::Vector3d::UnitX());
  ASSERT_EQ(m.collisions, 1);
  const sim::CollisionRecord& r = m.collision_records[0];
  EXPECT_EQ(r.cause, "mapped_static");
  EXPECT_EQ(r.surface_in_map, 1);
  EXPECT_EQ(r.flight_dir_in_fov, 1);
  EXPECT_TRUE(r.object_in_fov_1s);
}

}  // namespace
}  // namespace asaa
