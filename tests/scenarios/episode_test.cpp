// A run's resolved configuration: it says what flew (the paradigm, every
// --set, the world) and flies the same run again.

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <unistd.h>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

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

}  // namespace
}  // namespace asaa::scenarios
