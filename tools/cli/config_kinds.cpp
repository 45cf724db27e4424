#include "tools/cli/config_kinds.hpp"

#include <filesystem>

#include "scenarios/episode.hpp"
#include "sim/config/world_config.hpp"
#include "tools/experiment/experiment.hpp"

namespace asaa::tools {

const std::vector<ConfigKind>& ConfigKinds() {
  static const std::vector<ConfigKind> kinds = {
      MakeConfigKind<sim::WorldConfig>("world"),
      // a scenario is checked with the world it names; its dump keeps `world` as a path
      MakeConfigKind<scenarios::ScenarioConfig>(
          "scenario", [](const std::string& path, const ConfigSets& sets) {
            return scenarios::LoadScenario(path, sets).config;
          }),
      // an experiment is checked with every scenario x variant it plans (overrides included)
      MakeConfigKind<ExperimentConfig>("experiment", [](const std::string& path, const ConfigSets& sets) {
        return PlanSweep(LoadExperiment(path, sets), path).experiment;
      }),
      // scenario / experiment: added by their owners, one line each
  };
  return kinds;
}

namespace {

std::string KnownKinds() {
  std::string s;
  for (const auto& k : ConfigKinds()) s += (s.empty() ? "\"" : ", \"") + k.name + "\"";
  return s;
}

}  // namespace

const ConfigKind& FindConfigKind(const std::string& name) {
  for (const auto& k : ConfigKinds()) {
    if (k.name == name) return k;
  }
  throw config::ConfigError("unknown config kind \"" + name + "\" (known: " + KnownKinds() + ")");
}

std::string InferConfigKind(const std::string& path) {
  const std::string folder =
      std::filesystem::path(path).lexically_normal().parent_path().filename().string();
  if (folder == "worlds") return "world";
  if (folder == "scenarios") return "scenario";
  if (folder == "experiments") return "experiment";
  throw config::ConfigError(path + ": cannot infer the config kind from the folder \"" + folder +
                            "\" (expected worlds/, scenarios/ or experiments/); pass --kind (one of " +
                            KnownKinds() + ")");
}

}  // namespace asaa::tools
