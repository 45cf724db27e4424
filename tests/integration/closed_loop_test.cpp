// Closed-loop integration tests: the real ODE model, the real Bullet world,
// depth rendered by OSMesa, the full robot stack.

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"

namespace asaa {
namespace {

using scenarios::EpisodeOptions;
using scenarios::LoadScenario;
using scenarios::RunEpisode;

const std::vector<std::string>& Paradigms() { return core::ParadigmNames(); }

// the trajectory of every pedestrian, sampled each 0.1 s
using Crowd = std::vector<std::vector<double>>;

TEST(ClosedLoop, EveryScenarioAndParadigmRunsHalfASecond) {
  for (const std::string file : {"scenarios/street.yaml", "scenarios/arena.yaml"}) {
    const auto sc = LoadScenario(file);
    for (const std::string& p : Paradigms()) {
      EpisodeOptions o;
      o.paradigm = p;
      o.seed = 3;
      o.duration_s = 0.5;
      const sim::RunMetrics m = RunEpisode(sc, o);
      EXPECT_EQ(m.status, "ok") << file << " " << p << ": " << m.failure_reason;
      EXPECT_NEAR(m.sim_time_s, 0.5, 1e-9) << file << " " << p;
      EXPECT_GT(m.depth_frames, 10) << file << " " << p;
      EXPECT_EQ(m.crashes, 0) << file << " " << p;
    }
  }
}

TEST(ClosedLoop, AsaaReachesTheGoalOfAnEmptyStreetWithoutCollision) {
  const auto sc = LoadScenario("scenarios/street.yaml",
                               {"world.pedestrian_groups=[]", "task.goal_W=[24, 0, 1.5]", "task.timeout_s=60"});
  EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = 1;
  const sim::RunMetrics m = RunEpisode(sc, o);
  EXPECT_EQ(m.status, "ok") << m.failure_reason;
  EXPECT_EQ(m.goals_reached, 1);
  EXPECT_EQ(m.collisions, 0);
  EXPECT_EQ(m.crashes, 0);
  EXPECT_GT(m.mean_speed_mps, 0.5);
}

// a detector that answers before its depth image arrives (latency below the
// image delay, 0.03 s) is held until the image is there and lifted with it;
// before, every such detection was dropped and no track was ever confirmed
TEST(ClosedLoop, DetectionsFasterThanTheirImageStillMakeTracks) {
  for (const std::string latency : {"0", "0.01", "0.03", "0.18"}) {
    const auto sc = LoadScenario("scenarios/street.yaml",
                                 {"rates.detector_latency_s=" + latency, "task.timeout_s=20"});
    EpisodeOptions o;
    o.paradigm = "asaa";
    o.seed = 1;
    o.duration_s = 12.0;
    const sim::RunMetrics m = RunEpisode(sc, o);
    EXPECT_EQ(m.status, "ok") << latency << ": " << m.failure_reason;
    EXPECT_GT(m.detection_frames, 150) << latency;
    EXPECT_GE(m.tracks_confirmed, 10) << latency;
  }
}

TEST(ClosedLoop, NoParadigmCollidesAmongStaticObstacles) {
  // the arena's pillars and boxes, no dynamic obstacles, five seeds
  const auto sc = LoadScenario("scenarios/arena.yaml",
                               {"world.pedestrian_groups=[]", "task.goal_changes=2", "task.timeout_s=30"});
  for (const std::string& p : Paradigms()) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      EpisodeOptions o;
      o.paradigm = p;
      o.seed = seed;
      const sim::RunMetrics m = RunEpisode(sc, o);
      EXPECT_EQ(m.collisions + m.crashes, 0) << p << " seed " << seed;
      EXPECT_GT(m.distance_m, 2.0) << p << " seed " << seed;  // it flew, not just hovered
    }
  }
}

// Sec. III-E: "the flying robot might also intrude to the area close to the
// obstacles due to control error"; the second condition of
// eq:collision free_discrete lets it leave. Started 0.35 m from a pillar's
// surface (D_min is 0.5 m), every paradigm flies out and on to its goal.
TEST(ClosedLoop, ARobotStartedInsideDminLeavesIt) {
  const Eigen::Vector2d pillar(1.0, -1.0);
  const double pillar_r = 0.25;
  const auto sc = LoadScenario("scenarios/arena.yaml",
                               {"world.pedestrian_groups=[]", "task.start_W=[1.0, -1.6, 1.2]",
                                "task.start_yaw_deg=0", "task.goal_W=[2.3, -2.0, 1.2]",
                                "task.goal_changes=1", "task.timeout_s=60"});
  ASSERT_EQ(sc.config.robot.planner.end_point_rule, core::EndPointRule::kPaper);
  const double d_min = sc.config.robot.planner.d_min_static_m;
  for (const std::string& p : Paradigms()) {
    double first = -1.0, latest_inside_s = 0.0;
    EpisodeOptions o;
    o.paradigm = p;
    o.seed = 1;
    o.duration_s = 10.0;
    o.observer = [&](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
      const Eigen::Vector2d p_xy = loop.world().Quad().p_WB.head<2>();
      const double d = (p_xy - pillar).norm() - pillar_r;  // centre to the pillar's surface
      if (first < 0.0) first = d;
      if (d <= d_min) latest_inside_s = loop.world().Time();
    };
    const sim::RunMetrics m = RunEpisode(sc, o);
    EXPECT_EQ(m.status, "ok") << p << ": " << m.failure_reason;
    EXPECT_NEAR(first, 0.35, 0.01) << p;
    EXPECT_LT(latest_inside_s, 5.0) << p << ": still inside D_min at " << latest_inside_s << " s";
    EXPECT_EQ(m.collisions + m.crashes, 0) << p;
    EXPECT_EQ(m.goal_changes, 1) << p;  // it reached the goal's capture radius
  }
}

// a policy of the user's that fails ends its run as failed, with the reason
class ThrowingPolicy final : public core::GazePolicy {
 public:
  explicit ThrowingPolicy(const core::GazePolicyContext&) {}
  core::GazeTarget Plan(const core::GazeObservation& obs) override {
    if (obs.t_s > 1.0) throw std::runtime_error("no idea where to look");
    return {obs.body_yaw_W, std::nullopt};
  }
  std::string Name() const override { return "test_throws"; }
};
ASAA_REGISTER_GAZE_POLICY(test_throws, ThrowingPolicy);

class NanPolicy final : public core::GazePolicy {
 public:
  explicit NanPolicy(const core::GazePolicyContext&) {}
  core::GazeTarget Plan(const core::GazeObservation&) override { return {std::nan(""), std::nullopt}; }
  std::string Name() const override { return "test_nan"; }
};
ASAA_REGISTER_GAZE_POLICY(test_nan, NanPolicy);

TEST(ClosedLoop, AFailingGazePolicyFailsItsRunWithTheReason) {
  for (const char* actuator : {"servo", "body_yaw"}) {
    const auto sc = LoadScenario("scenarios/street.yaml", {"paradigm=throws", "policy.name=test_throws",
                                                          std::string("policy.actuator=") + actuator});
    EpisodeOptions o;
    o.duration_s = 3.0;
    const sim::RunMetrics m = RunEpisode(sc, o);
    EXPECT_EQ(m.status, "failed") << actuator;
    EXPECT_THAT(m.failure_reason, ::testing::MatchesRegex(
                                      "gaze policy \"test_throws\" failed at t = 1\\.[0-9]+ s: no idea where to look"));
    EXPECT_LT(m.sim_time_s, 1.2) << actuator;
    EXPECT_EQ(m.paradigm, "throws");
  }
  const auto nan = LoadScenario("scenarios/street.yaml",
                                {"paradigm=nan", "policy.name=test_nan", "policy.actuator=servo"});
  EpisodeOptions o;
  o.duration_s = 2.0;
  const sim::RunMetrics m = RunEpisode(nan, o);
  EXPECT_EQ(m.status, "failed");
  EXPECT_THAT(m.failure_reason, ::testing::HasSubstr("gaze policy \"test_nan\" returned a non-finite target at t = "));
}

// a built-in planner named as a policy, on a paradigm's actuator, is that paradigm
TEST(ClosedLoop, TheVelocityPlannerAsAPolicyOnTheServoIsRotatingVelocity) {
  EpisodeOptions o;
  o.seed = 2;
  o.duration_s = 5.0;
  o.paradigm = "rotating_velocity";
  sim::RunMetrics a = RunEpisode(LoadScenario("scenarios/street.yaml"), o);
  o.paradigm.clear();
  sim::RunMetrics b = RunEpisode(LoadScenario("scenarios/street.yaml", {"paradigm=velocity_on_servo",
                                                                      "policy.name=velocity",
                                                                      "policy.actuator=servo"}),
                                 o);
  EXPECT_EQ(b.paradigm, "velocity_on_servo");
  EXPECT_NE(a.config_hash, b.config_hash);
  b.paradigm = a.paradigm;
  b.config_hash = a.config_hash;
  EXPECT_EQ(a.ToJsonWithoutWallClock(), b.ToJsonWithoutWallClock());
}

// stepping an episode in pieces flies the same episode as running it whole
TEST(ClosedLoop, AnEpisodeSteppedInPiecesIsTheEpisodeRunWhole) {
  const auto sc = LoadScenario("scenarios/arena.yaml", {"task.goal_changes=2"});
  EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = 3;
  o.duration_s = 6.0;
  const std::string whole = RunEpisode(sc, o).ToJsonWithoutWallClock();
  scenarios::Episode e(sc, o);
  int steps = 0;
  while (!e.Step(0.37)) ++steps;
  EXPECT_GE(steps, 10);
  EXPECT_TRUE(e.Done());
  EXPECT_EQ(e.Finish().ToJsonWithoutWallClock(), whole);
  EXPECT_TRUE(e.Step(1.0));  // over: nothing more
}

TEST(ClosedLoop, PedestriansAreIdenticalAcrossParadigms) {
  const auto sc = LoadScenario("scenarios/street.yaml");
  std::vector<Crowd> crowds;
  for (const std::string& p : Paradigms()) {
    Crowd crowd;
    EpisodeOptions o;
    o.paradigm = p;
    o.seed = 5;
    o.duration_s = 3.0;
    o.observer = [&crowd](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
      if (loop.StepIndex() % 100 != 0) return;
      std::vector<double> s;
      for (const sim::PedestrianState& ped : loop.world().Pedestrians()) {
        s.push_back(ped.id);
        s.push_back(ped.p_W.x());
        s.push_back(ped.p_W.y());
      }
      crowd.push_back(s);
    };
    RunEpisode(sc, o);
    crowds.push_back(crowd);
  }
  ASSERT_FALSE(crowds[0].empty());
  for (std::size_t i = 1; i < crowds.size(); ++i) {
    EXPECT_EQ(crowds[i], crowds[0]) << Paradigms()[i];  // bit-identical
  }
}

TEST(ClosedLoop, SameSeedGivesIdenticalMetrics) {
  const auto sc = LoadScenario("scenarios/arena.yaml");
  EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = 2;
  o.duration_s = 4.0;
  const std::string a = RunEpisode(sc, o).ToJsonWithoutWallClock();
  const std::string b = RunEpisode(sc, o).ToJsonWithoutWallClock();
  EXPECT_EQ(a, b);
  o.seed = 3;
  const sim::RunMetrics c = RunEpisode(sc, o);
  EXPECT_EQ(c.status, "ok");
}

// RMS distance between the robot and its setpoint after an abrupt 90 deg goal change
double TrackingErrorAfterGoalChange(const std::string& paradigm) {
  const auto sc = LoadScenario("scenarios/street.yaml",
                               {"world.pedestrian_groups=[]", "world.objects=[]",
                                "task.start_W=[10, 0, 1.5]", "task.goal_W=[30, 0, 1.5]",
                                // replan once a second, so each primitive is flown open-loop for 1 s
                                "rates.planner_hz=1"});
  double sum_sq = 0.0;
  int n = 0;
  EpisodeOptions o;
  o.paradigm = paradigm;
  o.seed = 1;
  o.duration_s = 9.0;
  o.observer = [&](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
    auto& l = const_cast<sim::ClosedLoop&>(loop);
    const double t = loop.Time();
    if (std::abs(t - 4.0) < 0.5e-3) {
      const Eigen::Vector3d p = loop.world().Quad().p_WB;
      l.robot().SetGoal(p + Eigen::Vector3d(0.0, 15.0, 0.0));  // 90 deg to the left
    }
    if (t > 4.0 && t < 9.0) {
      const Eigen::Vector3d e = loop.world().Quad().p_WB - loop.robot().debug().setpoint.p_W;
      sum_sq += e.squaredNorm();
      ++n;
    }
  };
  const sim::RunMetrics m = RunEpisode(sc, o);
  EXPECT_EQ(m.collisions + m.crashes, 0) << paradigm;
  return n > 0 ? std::sqrt(sum_sq / n) : 0.0;
}

TEST(ClosedLoop, YawingToLookCostsTrackingAccuracy) {
  // paper Sec. III-A: yawing the body couples into the flight; a light head does not
  const double asaa = TrackingErrorAfterGoalChange("asaa");
  const double yaw_velocity = TrackingErrorAfterGoalChange("yaw_velocity");
  RecordProperty("rms_asaa_m", std::to_string(asaa));
  RecordProperty("rms_yaw_velocity_m", std::to_string(yaw_velocity));
  EXPECT_GT(yaw_velocity, 1.1 * asaa) << "asaa " << asaa << " m, yaw_velocity " << yaw_velocity << " m";
}

}  // namespace
}  // namespace asaa
