#include "tools/experiment/experiment.hpp"

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <stdexcept>

#include "scenarios/episode.hpp"
#include "sim/io/file.hpp"
#include "sim/config/yaml_config.hpp"
#include "tools/experiment/csv.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;
using config::ConfigError;

namespace {

[[noreturn]] void FailAt(const config::YamlTree& tree, const std::string& key_path,
                         const std::string& msg) {
  throw ConfigError(config::KeyLocation(tree, key_path) + key_path + ": " + msg);
}

bool IsNameChar(char c, bool variant) {
  if ((c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9')) return true;
  if (c == '_' || c == '-' || c == '.') return true;
  return variant && (c == '=' || c == ',' || c == '+');
}

/// Empty when `name` can be part of a run id, else what is wrong.
std::string BadName(const std::string& name, bool variant) {
  if (name.empty()) return "must not be empty";
  for (char c : name) {
    if (!IsNameChar(c, variant)) {
      return std::string("may hold only letters, digits and \"_-.") + (variant ? "=,+" : "") +
             "\", got \"" + name + "\"";
    }
  }
  if (name.find("__") != std::string::npos) return "must not contain \"__\", got \"" + name + "\"";
  if (name.find(".tmp.") != std::string::npos) return "must not contain \".tmp.\", got \"" + name + "\"";
  return "";
}

std::string SanitizeVariantName(std::string s) {
  for (char& c : s) {
    if (!IsNameChar(c, true)) c = '_';
  }
  while (s.find("__") != std::string::npos) s.replace(s.find("__"), 2, "_");
  return s;
}

struct VariantWithOrigin {
  ExperimentVariant variant;
  std::vector<std::string> set_paths;  // key path in the experiment file of each set
};

std::vector<VariantWithOrigin> ExpandVariantsWithOrigin(const ExperimentConfig& e) {
  std::vector<VariantWithOrigin> base;
  if (e.variants.empty()) {
    base.push_back({ExperimentVariant{e.grid.empty() ? "base" : "", {}, {}, "", {}}, {}});
  } else {
    for (std::size_t i = 0; i < e.variants.size(); ++i) {
      VariantWithOrigin v{e.variants[i], {}};
      for (std::size_t j = 0; j < v.variant.sets.size(); ++j) {
        v.set_paths.push_back("variants[" + std::to_string(i) + "].sets[" + std::to_string(j) + "]");
      }
      base.push_back(v);
    }
  }
  if (e.grid.empty()) return base;
  std::vector<VariantWithOrigin> out;
  for (const VariantWithOrigin& b : base) {
    // odometer over the grid axes, the first axis outermost
    std::vector<std::size_t> idx(e.grid.size(), 0);
    bool more = true;
    while (more) {
      VariantWithOrigin v = b;
      std::string suffix;
      for (std::size_t a = 0; a < e.grid.size(); ++a) {
        const std::string kv = e.grid[a].key + "=" + e.grid[a].values[idx[a]];
        suffix += (suffix.empty() ? "" : ",") + kv;
        v.variant.sets.push_back(kv);
        v.set_paths.push_back("grid[" + std::to_string(a) + "].values[" + std::to_string(idx[a]) + "]");
      }
      v.variant.name = SanitizeVariantName(b.variant.name.empty() ? suffix : b.variant.name + "," + suffix);
      out.push_back(v);
      more = false;
      for (std::size_t a = e.grid.size(); a-- > 0;) {
        if (++idx[a] < e.grid[a].values.size()) {
          more = true;
          break;
        }
        idx[a] = 0;
      }
    }
  }
  return out;
}

std::string ScenarioName(const ExperimentScenario& s) {
  return s.name.empty() ? fs::path(s.file).stem().string() : s.name;
}

bool Matches(const VideoSelector& v, const PlannedRun& r) {
  return (v.scenario.empty() || v.scenario == r.scenario) &&
         (v.paradigm.empty() || v.paradigm == r.paradigm) &&
         (v.variant.empty() || v.variant == r.variant) && (v.seed < 0 || v.seed == r.seed);
}

const std::vector<std::string>& PlanColumns() {
  static const std::vector<std::string> c = {"index", "run_id", "scenario", "variant",
                                             "paradigm", "seed", "config_hash"};
  return c;
}

}  // namespace

std::string PlanCsv(const std::vector<PlannedRun>& runs) {
  std::string s;
  for (std::size_t i = 0; i < PlanColumns().size(); ++i) s += (i ? "," : "") + PlanColumns()[i];
  s += "\n";
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const PlannedRun& r = runs[i];
    s += std::to_string(i) + "," + CsvField(r.id) + "," + CsvField(r.scenario) + "," +
         CsvField(r.variant) + "," + r.paradigm + "," + std::to_string(r.seed) + "," +
         r.config_hash + "\n";
  }
  return s;
}

std::vector<PlannedRun> ReadPlanCsv(const std::string& path) {
  const std::vector<std::vector<std::string>> rows = ParseCsv(sim::ReadTextFile(path));
  if (rows.empty() || rows[0] != PlanColumns()) throw std::runtime_error(path + ": not a sweep plan");
  std::vector<PlannedRun> runs;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const auto& f = rows[i];
    if (f.size() != PlanColumns().size()) {
      throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": expected " +
                               std::to_string(PlanColumns().size()) + " fields");
    }
    PlannedRun r;
    r.id = f[1];
    r.scenario = f[2];
    r.variant = f[3];
    r.paradigm = f[4];
    r.seed = std::atoi(f[5].c_str());
    r.config_hash = f[6];
    runs.push_back(r);
  }
  return runs;
}

namespace {

void CheckName(const config::YamlTree& tree, const std::string& key_path, const std::string& name,
               bool variant) {
  const std::string bad = BadName(name, variant);
  if (!bad.empty()) FailAt(tree, key_path, bad);
}

void CheckSets(const config::YamlTree& tree, const std::string& key_path, const std::vector<std::string>& sets) {
  for (std::size_t i = 0; i < sets.size(); ++i) {
    const std::size_t eq = sets[i].find('=');
    if (eq == std::string::npos || eq == 0) {
      FailAt(tree, key_path + "[" + std::to_string(i) + "]", "expected key.path=value, got \"" + sets[i] + "\"");
    }
  }
}

// names, seeds and overrides of the scenarios; their names
std::set<std::string> CheckScenarios(const config::YamlTree& tree, const ExperimentConfig& e) {
  if (e.scenarios.empty()) FailAt(tree, "scenarios", "expected at least one scenario");
  std::set<std::string> scenario_names;
  for (std::size_t i = 0; i < e.scenarios.size(); ++i) {
    const ExperimentScenario& s = e.scenarios[i];
    const std::string at = "scenarios[" + std::to_string(i) + "]";
    if (s.file.empty()) FailAt(tree, at + ".file", "must not be empty");
    const std::string name = ScenarioName(s);
    CheckName(tree, s.name.empty() ? at + ".file" : at + ".name", name, false);
    if (!scenario_names.insert(name).second) {
      FailAt(tree, s.name.empty() ? at + ".file" : at + ".name",
             "scenario name \"" + name + "\" used twice (give one a distinct `name`)");
    }
    if (s.seeds.values.empty()) FailAt(tree, at + ".seeds", "expected at least one seed");
    std::set<int> seen;
    for (int seed : s.seeds.values) {
      if (!seen.insert(seed).second) {
        FailAt(tree, at + ".seeds", "seed " + std::to_string(seed) + " listed twice");
      }
    }
    CheckSets(tree, at + ".sets", s.sets);
  }
  return scenario_names;
}

void CheckParadigms(const config::YamlTree& tree, const ExperimentConfig& e) {
  const std::vector<std::string> paradigms = e.ParadigmNames();
  if (paradigms.empty()) FailAt(tree, "paradigms", "expected at least one paradigm");
  std::set<std::string> seen;
  for (std::size_t i = 0; i < paradigms.size(); ++i) {
    if (!seen.insert(paradigms[i]).second) {
      FailAt(tree, "paradigms[" + std::to_string(i) + "]", "\"" + paradigms[i] + "\" listed twice");
    }
  }
}

// the grid's keys and values, the variants' names and overrides, and the
// names of their expansion
void CheckVariants(const config::YamlTree& tree, const ExperimentConfig& e) {
  std::set<std::string> keys;
  for (std::size_t i = 0; i < e.grid.size(); ++i) {
    const std::string at = "grid[" + std::to_string(i) + "]";
    if (e.grid[i].key.empty() || e.grid[i].key.find('=') != std::string::npos) {
      FailAt(tree, at + ".key", "expected a key path such as camera.fov_deg");
    }
    if (!keys.insert(e.grid[i].key).second) FailAt(tree, at + ".key", "key listed twice in the grid");
    if (e.grid[i].values.empty()) FailAt(tree, at + ".values", "expected at least one value");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < e.variants.size(); ++i) {
    const std::string at = "variants[" + std::to_string(i) + "]";
    CheckName(tree, at + ".name", e.variants[i].name, true);
    if (!names.insert(e.variants[i].name).second) {
      FailAt(tree, at + ".name", "variant name \"" + e.variants[i].name + "\" used twice");
    }
    CheckSets(tree, at + ".sets", e.variants[i].sets);
    const ExperimentVariant& v = e.variants[i];
    std::set<std::string> runs;
    const std::vector<std::string> paradigms = e.ParadigmNames();
    for (std::size_t j = 0; j < v.paradigms.size(); ++j) {
      const std::string pj = at + ".paradigms[" + std::to_string(j) + "]";
      if (std::find(paradigms.begin(), paradigms.end(), v.paradigms[j]) == paradigms.end())
        FailAt(tree, pj, "\"" + v.paradigms[j] + "\" is not among the experiment's paradigms");
      if (!runs.insert(v.paradigms[j]).second) FailAt(tree, pj, "\"" + v.paradigms[j] + "\" listed twice");
    }
    if (v.share_from.empty()) continue;
    if (!e.grid.empty()) FailAt(tree, at + ".share_from", "expected no grid beside a variant that shares runs");
    if (v.paradigms.empty())
      FailAt(tree, at + ".share_from", "expected the variant's own paradigms (paradigms: [...]) beside share_from");
    std::size_t k = 0;
    while (k < i && e.variants[k].name != v.share_from) ++k;
    if (k == i) FailAt(tree, at + ".share_from", "expected the name of an earlier variant, got \"" + v.share_from + "\"");
    const ExperimentVariant& from = e.variants[k];
    if (!from.share_from.empty())
      FailAt(tree, at + ".share_from", "variant \"" + from.name + "\" shares runs itself; name the one it shares from");
    for (const std::string& p : e.ParadigmNames()) {
      const bool from_runs = from.paradigms.empty() ||
                             std::find(from.paradigms.begin(), from.paradigms.end(), p) != from.paradigms.end();
      if (runs.count(p) == 0 && !from_runs)
        FailAt(tree, at + ".share_from", "variant \"" + from.name + "\" does not run \"" + p + "\" either");
    }
  }
  std::set<std::string> expanded;
  for (const VariantWithOrigin& v : ExpandVariantsWithOrigin(e)) {
    if (!expanded.insert(v.variant.name).second) {
      FailAt(tree, e.grid.empty() ? "variants" : "grid", "two variants get the name \"" + v.variant.name + "\"");
    }
  }
}

// the clip size and the video selectors (they name scenarios and paradigms of the experiment)
void CheckMedia(const config::YamlTree& tree, const ExperimentConfig& e, const std::set<std::string>& scenario_names) {
  const std::string& size = e.clips.size;
  const std::size_t x = size.find('x');
  const bool ok = x != std::string::npos && x > 0 && x + 1 < size.size() &&
                  size.find_first_not_of("0123456789x") == std::string::npos && size.find('x', x + 1) == std::string::npos;
  if (!ok) FailAt(tree, "clips.size", "expected WxH in pixels, e.g. 960x540, got \"" + size + "\"");
  for (std::size_t i = 0; i < e.video.size(); ++i) {
    const VideoSelector& v = e.video[i];
    const std::string at = "video[" + std::to_string(i) + "]";
    if (!v.scenario.empty() && scenario_names.count(v.scenario) == 0) {
      FailAt(tree, at + ".scenario", "no scenario named \"" + v.scenario + "\"");
    }
    const std::vector<std::string> paradigms = e.ParadigmNames();
    if (!v.paradigm.empty() && std::find(paradigms.begin(), paradigms.end(), v.paradigm) == paradigms.end()) {
      FailAt(tree, at + ".paradigm", "\"" + v.paradigm + "\" is not among the experiment's paradigms");
    }
  }
}

}  // namespace

ExperimentConfig LoadExperiment(const std::string& path, const std::vector<std::string>& sets) {
  config::YamlTree tree = config::YamlTree::FromFile(path);
  tree.ApplySets(sets);
  ExperimentConfig e;
  config::LoadYamlNode(tree, "", &e);
  // what spans fields, in file order
  CheckName(tree, "name", e.name, false);
  const std::set<std::string> scenario_names = CheckScenarios(tree, e);
  CheckParadigms(tree, e);
  CheckSets(tree, "sets", e.sets);
  CheckVariants(tree, e);
  for (std::size_t i = 0; i < e.variants.size(); ++i) {
    for (std::size_t j = 0; j < e.variants[i].scenarios.size(); ++j) {
      if (scenario_names.count(e.variants[i].scenarios[j]) == 0)
        FailAt(tree, "variants[" + std::to_string(i) + "].scenarios[" + std::to_string(j) + "]",
               "no scenario named \"" + e.variants[i].scenarios[j] + "\"");
    }
  }
  CheckMedia(tree, e, scenario_names);
  return e;
}

std::vector<ExperimentVariant> ExpandVariants(const ExperimentConfig& experiment) {
  std::vector<ExperimentVariant> out;
  for (const VariantWithOrigin& v : ExpandVariantsWithOrigin(experiment)) out.push_back(v.variant);
  return out;
}

namespace {

// the overrides of one scenario x variant, in order (experiment, scenario,
// variant, command line), with the key path of each in the experiment file
// ("" for the command line's)
struct Overrides {
  std::vector<std::string> sets;
  std::vector<std::string> origins;
};

Overrides CollectOverrides(const ExperimentConfig& e, std::size_t si, const VariantWithOrigin& v,
                           const std::vector<std::string>& run_sets) {
  Overrides o;
  const std::string at = "scenarios[" + std::to_string(si) + "]";
  auto add = [&](const std::string& set, const std::string& origin) {
    o.sets.push_back(set);
    o.origins.push_back(origin);
  };
  for (std::size_t i = 0; i < e.sets.size(); ++i) add(e.sets[i], "sets[" + std::to_string(i) + "]");
  const std::vector<std::string>& ss = e.scenarios[si].sets;
  for (std::size_t i = 0; i < ss.size(); ++i) add(ss[i], at + ".sets[" + std::to_string(i) + "]");
  for (std::size_t i = 0; i < v.variant.sets.size(); ++i) {
    add(v.variant.sets[i], i < v.set_paths.size() ? v.set_paths[i] : "");
  }
  for (const std::string& r : run_sets) add(r, "");
  return o;
}

// "FILE:LINE:COL: key_path: " in the experiment file (parsed again: only errors need it)
std::string WhereInFile(const std::string& experiment_path, const std::string& key_path) {
  try {
    return config::KeyLocation(config::YamlTree::FromFile(experiment_path), key_path) + key_path + ": ";
  } catch (const std::exception&) {
    return experiment_path + ": " + key_path + ": ";
  }
}

// the scenario with its overrides; an error points at the experiment file's
// line that holds the override at fault (or the scenario's file entry)
scenarios::LoadedScenario LoadPlannedScenario(const std::string& experiment_path, std::size_t si,
                                              const ExperimentScenario& s, const VariantWithOrigin& v,
                                              const Overrides& o) {
  try {
    return scenarios::LoadScenario(s.file, o.sets);
  } catch (const std::exception& ex) {
    const std::string msg = ex.what();
    if (msg.compare(0, 6, "--set ") != 0) {
      throw ConfigError(WhereInFile(experiment_path, "scenarios[" + std::to_string(si) + "].file") + msg);
    }
    for (std::size_t i = 0; i < o.sets.size(); ++i) {
      const std::string head = "--set " + o.sets[i] + ": ";
      if (!o.origins[i].empty() && msg.compare(0, head.size(), head) == 0) {
        throw ConfigError(WhereInFile(experiment_path, o.origins[i]) + "scenario \"" + ScenarioName(s) +
                          "\", variant \"" + v.variant.name + "\": " + msg);
      }
    }
    throw ConfigError(msg);
  }
}

// the runs of one loaded scenario x variant: paradigms x seeds
void AppendRuns(const ExperimentConfig& e, const ExperimentScenario& s, const VariantWithOrigin& v,
                const Overrides& o, const scenarios::LoadedScenario& loaded, std::vector<PlannedRun>* runs) {
  for (const std::string& p : e.ParadigmNames()) {
    const std::vector<std::string>& own = v.variant.paradigms;
    if (!own.empty() && std::find(own.begin(), own.end(), p) == own.end()) continue;
    for (int seed : s.seeds.values) {
      PlannedRun r;
      r.scenario = ScenarioName(s);
      r.scenario_file = s.file;
      r.scenario_type = NameOf(loaded.config.task.type);
      r.variant = v.variant.name;
      r.paradigm = p;
      r.seed = seed;
      r.sets = o.sets;
      scenarios::LoadedScenario flown = loaded;
      const auto entry = std::find_if(e.paradigm_entries.begin(), e.paradigm_entries.end(),
                                      [&](const ParadigmEntry& x) { return x.name == p; });
      if (entry != e.paradigm_entries.end() && !entry->policy.empty()) {
        // a policy's runs: its name and actuator are sets of each run
        core::PolicyParams policy = loaded.config.robot.policy;
        policy.name = entry->policy;
        policy.actuator = entry->actuator;
        r.sets.push_back("policy.name=" + entry->policy);
        r.sets.push_back("policy.actuator=" + entry->actuator);
        scenarios::SetParadigm(&flown, p, &policy);
      } else {
        scenarios::SetParadigm(&flown, p);
      }
      r.config_hash = scenarios::HashText(flown.resolved_yaml);
      r.timeout_s = loaded.config.task.timeout_s;
      r.id = r.scenario + "__" + p + "__" + r.variant + "__s" + std::to_string(seed);
      for (const VideoSelector& vs : e.video) r.video = r.video || Matches(vs, r);
      runs->push_back(r);
    }
  }
}

}  // namespace

SweepPlan PlanSweep(const ExperimentConfig& e, const std::string& experiment_path,
                    const std::vector<std::string>& run_sets) {
  SweepPlan plan;
  plan.experiment = e;
  plan.experiment_path = experiment_path;
  const std::vector<VariantWithOrigin> variants = ExpandVariantsWithOrigin(e);
  for (std::size_t si = 0; si < e.scenarios.size(); ++si) {
    for (const VariantWithOrigin& v : variants) {
      const std::vector<std::string>& only = v.variant.scenarios;
      if (!only.empty() && std::find(only.begin(), only.end(), ScenarioName(e.scenarios[si])) == only.end()) continue;
      const Overrides o = CollectOverrides(e, si, v, run_sets);
      const scenarios::LoadedScenario loaded = LoadPlannedScenario(experiment_path, si, e.scenarios[si], v, o);
      AppendRuns(e, e.scenarios[si], v, o, loaded, &plan.runs);
    }
  }
  return plan;
}

void ParseShard(const std::string& text, int* k, int* n) {
  const std::size_t slash = text.find('/');
  bool ok = slash != std::string::npos && slash > 0 && slash + 1 < text.size();
  if (ok) {
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (i != slash && !std::isdigit(static_cast<unsigned char>(text[i]))) ok = false;
    }
  }
  if (ok) {
    *k = std::atoi(text.substr(0, slash).c_str());
    *n = std::atoi(text.substr(slash + 1).c_str());
    ok = *n >= 1 && *k >= 1 && *k <= *n;
  }
  if (!ok) {
    throw std::invalid_argument("--shard " + text + ": expected K/N with 1 <= K <= N, e.g. 2/4");
  }
}

std::vector<PlannedRun> ShardRuns(const std::vector<PlannedRun>& runs, int k, int n) {
  std::vector<PlannedRun> out;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (static_cast<int>(i % static_cast<std::size_t>(n)) == k - 1) out.push_back(runs[i]);
  }
  return out;
}

}  // namespace asaa::tools
