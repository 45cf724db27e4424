#pragma once
// The kinds of configuration file `asaa config` knows: a table of
// {name, check, dump}. A file's kind is given by --kind or inferred from its
// folder (worlds/ -> world, scenarios/ -> scenario, experiments/ -> experiment).
// To add a kind, add one line to the table in config_kinds.cpp.

#include <functional>
#include <string>
#include <vector>

#include "sim/config/yaml_config.hpp"

namespace asaa::tools {

using ConfigSets = std::vector<std::string>;

struct ConfigKind {
  std::string name;  // e.g. "world"
  // loads and validates the file (after the --set overrides); throws ConfigError
  std::function<void(const std::string& path, const ConfigSets& sets)> check;
  // the fully resolved YAML (every field) of the loaded file
  std::function<std::string(const std::string& path, const ConfigSets& sets)> dump;
};

/// A kind whose file loads into T with `load` (default: LoadYamlFile<T>).
template <class T>
ConfigKind MakeConfigKind(
    const std::string& name,
    std::function<T(const std::string&, const ConfigSets&)> load =
        [](const std::string& path, const ConfigSets& sets) { return config::LoadYamlFile<T>(path, sets); }) {
  ConfigKind k;
  k.name = name;
  k.check = [load](const std::string& path, const ConfigSets& sets) { (void)load(path, sets); };
  k.dump = [load](const std::string& path, const ConfigSets& sets) {
    return config::DumpYaml(load(path, sets));
  };
  return k;
}

/// Every registered kind (built once, immutable).
const std::vector<ConfigKind>& ConfigKinds();

/// The kind called `name`; throws ConfigError naming the known kinds.
const ConfigKind& FindConfigKind(const std::string& name);

/// The kind name for `path` from its parent folder ("worlds/x.yaml" ->
/// "world"); throws ConfigError asking for --kind when the folder says nothing.
std::string InferConfigKind(const std::string& path);

}  // namespace asaa::tools
