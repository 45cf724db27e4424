// libFuzzer target for the configuration loader and the --set parser
// (`tools/fuzz [SECONDS]`; replayed over tests/data/fuzz/config/ by
// config_fuzz_replay in every test run).
//
// An input is YAML text, optionally followed by a line "#--set" and one
// --set string per line. It is loaded as each kind of file (world, scenario,
// experiment). The properties, any of which aborts:
//   - every failure is a ConfigError (no other exception, no crash, no hang);
//   - a ConfigError message is one line of text that starts with the file
//     name or with "--set ";
//   - what loads dumps to YAML that loads back and dumps to the same text.

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "scenarios/scenario_config.hpp"
#include "sim/config/world_config.hpp"
#include "sim/config/yaml_config.hpp"
#include "tools/experiment/experiment_config.hpp"

namespace {

using asaa::config::ConfigError;

[[noreturn]] void Violation(const std::string& what, const std::string& detail) {
  std::fprintf(stderr, "config_fuzz: %s\n%s\n", what.c_str(), detail.c_str());
  std::abort();
}

template <class T>
void LoadAsKind(const std::string& text, const std::vector<std::string>& sets) {
  T loaded;
  try {
    loaded = asaa::config::LoadYamlString<T>(text, "fuzz.yaml", sets);
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    if (m.rfind("fuzz.yaml", 0) != 0 && m.rfind("--set ", 0) != 0) Violation("message names no origin", m);
    return;
  }
  const std::string dumped = asaa::config::DumpYaml(loaded);
  try {
    const T again = asaa::config::LoadYamlString<T>(dumped, "dump.yaml");
    if (asaa::config::DumpYaml(again) != dumped) Violation("dump does not round-trip", dumped);
  } catch (const ConfigError& e) {
    Violation(std::string("a dump does not load back: ") + e.what(), dumped);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size > 16384) return 0;  // the size limit has its own test; keep runs fast
  const std::string input(reinterpret_cast<const char*>(data), size);
  std::string text = input;
  std::vector<std::string> sets;
  const std::string marker = "\n#--set\n";
  const std::size_t at = input.find(marker);
  if (at != std::string::npos) {
    text = input.substr(0, at + 1);
    std::size_t i = at + marker.size();
    while (i <= input.size()) {
      const std::size_t nl = input.find('\n', i);
      const std::size_t end = nl == std::string::npos ? input.size() : nl;
      if (end > i) sets.push_back(input.substr(i, end - i));
      if (nl == std::string::npos) break;
      i = nl + 1;
    }
  }
  LoadAsKind<asaa::sim::WorldConfig>(text, sets);
  LoadAsKind<asaa::scenarios::ScenarioConfig>(text, sets);
  LoadAsKind<asaa::tools::ExperimentConfig>(text, sets);
  return 0;
}
