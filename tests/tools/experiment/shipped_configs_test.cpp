// Every shipped configuration file (each *.yaml under worlds/, scenarios/
// and experiments/, found by listing the folders, so a new file is tested
// too) dumps to YAML that loads back to the same structs (compared through a
// second dump, which writes every field); every experiment plans.

#include <algorithm>
#include <filesystem>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/episode.hpp"
#include "scenarios/scenario_config.hpp"
#include "sim/config/world_config.hpp"
#include "sim/config/yaml_config.hpp"
#include "tools/experiment/experiment_config.hpp"
#include "tools/experiment/experiment.hpp"

namespace asaa {
namespace {

template <class T>
void ExpectRoundTrip(const T& loaded, const std::string& file) {
  const std::string dump = config::DumpYaml(loaded);
  const T again = config::LoadYamlString<T>(dump, file + " (dump)");
  EXPECT_EQ(config::DumpYaml(again), dump) << file;
}

/// The *.yaml files of a folder, sorted.
std::vector<std::string> YamlFiles(const std::string& dir) {
  std::vector<std::string> out;
  for (const auto& e : std::filesystem::directory_iterator(dir)) {
    if (e.is_regular_file() && e.path().extension() == ".yaml") out.push_back(e.path().generic_string());
  }
  std::sort(out.begin(), out.end());
  return out;
}

TEST(ShippedConfigs, WorldsRoundTrip) {
  const std::vector<std::string> files = YamlFiles("worlds");
  EXPECT_GE(files.size(), 2u);
  for (const std::string& f : files) ExpectRoundTrip(config::LoadYamlFile<sim::WorldConfig>(f), f);
}

TEST(ShippedConfigs, ScenariosRoundTrip) {
  const std::vector<std::string> files = YamlFiles("scenarios");
  EXPECT_GE(files.size(), 2u);
  for (const std::string& f : files) ExpectRoundTrip(scenarios::LoadScenario(f).config, f);
}

TEST(ShippedConfigs, ExperimentsRoundTripAndPlan) {
  const std::vector<std::string> files = YamlFiles("experiments");
  EXPECT_GE(files.size(), 5u);
  for (const std::string& f : files) {
    ExpectRoundTrip(config::LoadYamlFile<tools::ExperimentConfig>(f), f);
    EXPECT_FALSE(tools::PlanSweep(tools::LoadExperiment(f), f).runs.empty()) << f;
  }
}

}  // namespace
}  // namespace asaa
