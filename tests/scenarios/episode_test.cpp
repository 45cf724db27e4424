// A run's resolved configuration: it says what flew (the paradigm, every
// --set, the world) and flies the same run again.

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <stdexcept>

#include <unistd.h>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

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
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("asaa_episode_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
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
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace asaa::scenarios
