// A run's resolved configuration: it says what flew (the paradigm, every
// --set, the world) and flies the same run again.

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <set>
#include <stdexcept>

#include <unistd.h>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "core/units.hpp"
#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"

namespace asaa::scenarios {
namespace {

using ::testing::HasSubstr;

TEST(Episode, TheResolvedConfigurationNamesTheParadigmFlownAndHashesIt) {
  std::set<std::string> hashes;
  for (const std::string& p : core::ParadigmNames()) {
    LoadedScenario sc = LoadScenario("scenarios/street.yaml");
    SetParadigm(&sc, p);
    EXPECT_THAT(sc.resolved_yaml, HasSubstr("paradigm: \"" + p + "\"\n"));
    hashes.insert(HashText(sc.resolved_yaml));
  }
  EXPECT_EQ(hashes.size(), core::ParadigmNames().size());
  LoadedScenario sc = LoadScenario("scenarios/street.yaml");
  EXPECT_THROW(SetParadigm(&sc, "owl"), std::invalid_argument);
}

TEST(Episode, ARunsConfigurationFliesTheSameRunAgainForEveryParadigm) {
  const test::ScratchDir scratch("episode_test");
  const std::filesystem::path dir = scratch.path();
  for (const std::string& p : core::ParadigmNames()) {
    LoadedScenario sc = LoadScenario("scenarios/arena.yaml", {"planner.k_goal=1.5", "world.density_scale=2"});
    SetParadigm(&sc, p);
    EpisodeOptions o;
    o.seed = 4;
    o.duration_s = 1.0;
    const sim::RunMetrics first = RunEpisode(sc, o);
    const std::string file = (dir / (p + ".yaml")).string();
    std::ofstream(file) << sc.resolved_yaml;
    const LoadedScenario again = LoadScenario(file);
    EXPECT_EQ(again.resolved_yaml, sc.resolved_yaml) << p;
    EXPECT_EQ(again.config.robot.paradigm, p);
    EXPECT_DOUBLE_EQ(again.world.density_scale, 2.0);
    const sim::RunMetrics second = RunEpisode(again, o);
    EXPECT_EQ(second.paradigm, p);
    EXPECT_EQ(second.ToJsonWithoutWallClock(), first.ToJsonWithoutWallClock()) << p;
  }
}

// "no value" is one thing everywhere: with no pedestrian in the world the
// clearance to pedestrians is JSON null and an empty CSV cell (it was the
// string "inf" in one place and 1000 in another)
TEST(Episode, NoValueIsNullInJsonAndEmptyInCsv) {
  const LoadedScenario sc = LoadScenario("scenarios/street.yaml", {"world.density_scale=0"});
  EpisodeOptions o;
  o.seed = 1;
  o.duration_s = 0.3;
  const sim::RunMetrics m = RunEpisode(sc, o);
  EXPECT_THAT(m.ToJsonWithoutWallClock(), ::testing::HasSubstr("\"min_clearance_pedestrian_m\": null,"));
  const std::vector<std::string>& cols = sim::MetricColumns();
  const auto at = std::find(cols.begin(), cols.end(), "min_clearance_pedestrian_m") - cols.begin();
  ASSERT_LT(at, static_cast<long>(cols.size()));
  EXPECT_EQ(sim::MetricRow(m)[static_cast<std::size_t>(at)], "");
  const auto st = std::find(cols.begin(), cols.end(), "min_clearance_static_m") - cols.begin();
  EXPECT_GT(std::stod(sim::MetricRow(m)[static_cast<std::size_t>(st)]), 0.0);
}

// distance from a ground point to a primitive's footprint (m)
double FootprintGap(const sim::ObjectConfig& o, const Eigen::Vector2d& g) {
  const Eigen::Vector2d d = g - o.position.head<2>();
  if (o.type == sim::ObjectType::kCylinder) return d.norm() - o.radius;
  const double yaw = core::DegToRad(o.yaw_deg);
  const Eigen::Vector2d local(std::cos(yaw) * d.x() + std::sin(yaw) * d.y(),
                              -std::sin(yaw) * d.x() + std::cos(yaw) * d.y());
  const Eigen::Vector2d out = (local.cwiseAbs() - 0.5 * o.size.head<2>()).cwiseMax(0.0);
  return out.norm();
}

// the owl-and-rat escape rule: a new goal lies on the far side of the centre,
// at least goal_min_radius_m from it, inside the arena less the margin, and
// clear of every static object by goal_margin_m; the same seed, the same goals
TEST(Episode, EscapeGoalsLieAcrossTheArenaAndClearOfObjects) {
  const LoadedScenario sc = LoadScenario("scenarios/arena.yaml");
  const TaskConfig& task = sc.config.task;
  ASSERT_FALSE(sc.world.objects.empty());
  std::mt19937_64 rng(7), again(7), where(3);
  std::uniform_real_distribution<double> u(-task.arena_half_size_m, task.arena_half_size_m);
  const Eigen::Vector2d c = task.arena_centre_W;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector3d p_W(c.x() + u(where), c.y() + u(where), 1.5);
    const Eigen::Vector3d g = SampleEscapeGoal(task, sc.world, p_W, &rng);
    EXPECT_EQ(g, SampleEscapeGoal(task, sc.world, p_W, &again));
    const Eigen::Vector2d r = g.head<2>() - c;
    EXPECT_LT(r.dot(p_W.head<2>() - c), 0.0) << i;
    EXPECT_GE(r.norm(), task.goal_min_radius_m) << i;
    EXPECT_LE(r.cwiseAbs().maxCoeff(), task.arena_half_size_m - task.goal_margin_m) << i;
    EXPECT_EQ(g.z(), task.goal_W.z());
    for (const sim::ObjectConfig& o : sc.world.objects) EXPECT_GE(FootprintGap(o, g.head<2>()), task.goal_margin_m) << i << " " << o.name;
  }
  // an arena with no free place left: the goal mirrors the robot through the centre
  sim::WorldConfig full = sc.world;
  sim::ObjectConfig slab;
  slab.type = sim::ObjectType::kBox;
  slab.position = Eigen::Vector3d(c.x(), c.y(), 0.05);
  slab.size = Eigen::Vector3d(4.0 * task.arena_half_size_m, 4.0 * task.arena_half_size_m, 0.1);
  full.objects.push_back(slab);
  const Eigen::Vector3d g = SampleEscapeGoal(task, full, Eigen::Vector3d(c.x() + 1.0, c.y() + 2.0, 1.5), &rng);
  EXPECT_DOUBLE_EQ(g.x(), c.x() - 1.0);
  EXPECT_DOUBLE_EQ(g.y(), c.y() - 2.0);
}

}  // namespace
}  // namespace asaa::scenarios
