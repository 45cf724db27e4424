// Every shipped configuration file dumps to YAML that loads back to the same
// structs (compared through a second dump, which writes every field).

#include <string>

#include <gtest/gtest.h>

#include "scenarios/episode.hpp"
#include "scenarios/scenario_config.hpp"
#include "sim/world_config.hpp"
#include "sim/yaml_config.hpp"
#include "tools/experiment_config.hpp"

namespace asaa {
namespace {

template <class T>
void ExpectRoundTrip(const T& loaded, const std::string& file) {
  const std::string dump = config::DumpYaml(loaded);
  const T again = config::LoadYamlString<T>(dump, file + " (dump)");
  EXPECT_EQ(config::DumpYaml(again), dump) << file;
}

TEST(ShippedConfigs, WorldsRoundTrip) {
  for (const std::string f : {"worlds/street.yaml", "worlds/arena.yaml"}) {
    ExpectRoundTrip(config::LoadYamlFile<sim::WorldConfig>(f), f);
  }
}

TEST(ShippedConfigs, ScenariosRoundTrip) {
  for (const std::string f : {"scenarios/street.yaml", "scenarios/arena.yaml"}) {
    ExpectRoundTrip(scenarios::LoadScenario(f).config, f);
  }
}

TEST(ShippedConfigs, ExperimentsRoundTrip) {
  for (const std::string f : {"experiments/paper.yaml", "experiments/quick.yaml", "experiments/ci.yaml",
                              "experiments/ablations.yaml"}) {
    ExpectRoundTrip(config::LoadYamlFile<tools::ExperimentConfig>(f), f);
  }
}

}  // namespace
}  // namespace asaa
