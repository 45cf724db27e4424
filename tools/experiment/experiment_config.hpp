#pragma once
// The schema of an experiment file (experiments/*.yaml): scenarios x
// paradigms x seeds x parameter overrides (a grid and/or named variants),
// video selectors and regression tolerances. Loaded strictly by
// asaa::config (LoadExperiment in tools/experiment/experiment.hpp adds the checks that span
// fields: unique names, non-empty lists).
//
//   name: paper
//   scenarios:
//     - file: scenarios/street.yaml
//       seeds: {first: 1, count: 12}     # or a list: [1, 2, 3]
//       sets: ["task.timeout_s=60"]      # applied to this scenario's runs
//   paradigms: [asaa, yaw_velocity]      # default: all four
//   sets: []                             # applied to every run
//   grid: [{key: camera.fov_deg, values: [60, 80]}]   # variants "camera.fov_deg=60", ...
//   variants: [{name: no_sync, sets: ["use_time_sync=false"]}]
//   variants: [{name: paper}, {name: authors, sets: ["gaze.cost_form=authors"],
//               paradigms: [asaa, yaw_planned], share_from: paper}]
//   jobs: 2
//   video: [{scenario: street, paradigm: asaa, seed: 1}]
//   clips: {max_per_run: 5, size: 960x540}   # collision clips of every run

#include <algorithm>
#include <string>
#include <vector>

#include "core/serialize.hpp"
#include "scenarios/episode.hpp"
#include "sim/config/yaml_config.hpp"

namespace asaa::tools {

/// Seeds of a scenario: a list of integers, or in the file a range
/// `{first: F, count: N}` (F, F+1, ..., F+N-1).
struct SeedList {
  std::vector<int> values;
};

/// The `{first, count}` form of SeedList.
struct SeedRange {
  int first = 1;   // first seed (-)
  int count = 1;   // number of consecutive seeds (-)
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("first", &first, Check().In(0, scenarios::kMaxSeed).Required());
    a->Visit("count", &count, Check().In(1, 100000).Required());
  }
};

struct ExperimentScenario {
  std::string file;               // scenario file, relative to the working directory
  std::string name;               // run-id stem; empty: the file's stem
  SeedList seeds;                 // the same seeds for every paradigm (paired comparisons)
  std::vector<std::string> sets;  // key.path=value overrides for this scenario's runs
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("file", &file, Check().Required());
    a->Visit("name", &name);
    a->Visit("seeds", &seeds, Check().In(0, scenarios::kMaxSeed).Required());
    a->Visit("sets", &sets);
  }
};

/// One axis of a grid: every value of `key` (a --set key path).
struct GridAxis {
  std::string key;
  std::vector<std::string> values;  // YAML scalars, passed as `key=value`
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("key", &key, Check().Required());
    a->Visit("values", &values, Check().Required());
  }
};

/// A named set of overrides (an ablation). A variant whose overrides change
/// only some paradigms (gaze.cost_form changes only the multi-objective
/// ones) runs just those and names, in `share_from`, an earlier variant
/// whose runs of the other paradigms stand for its own in the report: the
/// same seeds, the same configuration but for keys they do not read.
struct ExperimentVariant {
  std::string name;
  std::vector<std::string> sets;
  std::vector<std::string> paradigms;  // the paradigms it runs; empty: the experiment's
  std::string share_from;              // the variant whose runs stand for the paradigms it omits
  std::vector<std::string> scenarios;  // the scenarios (names) it runs in; empty: every one
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, Check().Required());
    a->Visit("sets", &sets);
    a->Visit("paradigms", &paradigms,
             Check().OneOf({"asaa", "rotating_velocity", "yaw_planned", "yaw_velocity"}));
    a->Visit("share_from", &share_from);
    a->Visit("scenarios", &scenarios);
  }
};

/// Which runs record a video; an empty field (or seed -1) matches any.
struct VideoSelector {
  std::string scenario;  // scenario name (run-id stem)
  std::string paradigm;
  std::string variant;
  int seed = -1;
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("scenario", &scenario);
    a->Visit("paradigm", &paradigm);
    a->Visit("variant", &variant);
    a->Visit("seed", &seed, Check().AtLeast(-1));
  }
};

/// Collision clips of every run (`asaa run --clips`): an MP4 of each of the
/// first max_per_run collision encounters, 3 s before to 1 s after its first
/// contact, in DIR/runs/<id>/clips/.
struct ClipOptions {
  int max_per_run = 0;           // clips per run (-); 0: none
  std::string size = "960x540";  // frame size WxH (px)
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("max_per_run", &max_per_run, Check().In(0, 1000));
    a->Visit("size", &size);
  }
};

/// Tolerances of `asaa regress`: a sum (over the runs of a scenario x
/// paradigm group) regresses when now > baseline + max(abs, rel * baseline).
struct RegressTolerance {
  double abs_tolerance = 2.0;  // events (-)
  double rel_tolerance = 0.5;  // fraction of the baseline (-)
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("abs_tolerance", &abs_tolerance, Check().NonNegative());
    a->Visit("rel_tolerance", &rel_tolerance, Check().NonNegative());
  }
};

/// A paradigm of an experiment given as a map: a run of a gaze policy of the
/// user's under a name of its own, e.g. {name: look_behind, policy:
/// examples/policies/look_behind.py:LookBehind, actuator: servo}.
struct PolicyParadigm {
  std::string name;
  std::string policy;    // policy.name of its runs
  std::string actuator;  // policy.actuator of its runs
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, Check().Required());
    a->Visit("policy", &policy, Check().Required());
    a->Visit("actuator", &actuator, Check().Required().OneOf({"servo", "body_yaw"}));
  }
};

/// One entry of `paradigms:`: a built-in paradigm's name, or a PolicyParadigm map.
struct ParadigmEntry {
  std::string name;
  std::string policy;    // empty: a built-in paradigm
  std::string actuator;
};

struct ExperimentConfig {
  std::string name;         // experiment name ([A-Za-z0-9_.-]); default output results/<name>
  std::string description;  // free text
  std::vector<ExperimentScenario> scenarios;
  std::vector<ParadigmEntry> paradigm_entries = {{"asaa", "", ""}, {"rotating_velocity", "", ""},
                                                 {"yaw_planned", "", ""}, {"yaw_velocity", "", ""}};
  std::vector<std::string> sets;            // overrides applied to every run
  std::vector<GridAxis> grid;               // cartesian product -> variants "k1=v1,k2=v2"
  std::vector<ExperimentVariant> variants;  // named variants (ablations)
  int jobs = 2;                             // parallel runs unless --jobs says otherwise
  std::vector<VideoSelector> video;         // runs that record video.mp4
  ClipOptions clips;                        // collision clips of every run
  RegressTolerance regress;
  /// The paradigms' names, in order.
  [[nodiscard]] std::vector<std::string> ParadigmNames() const {
    std::vector<std::string> names;
    for (const ParadigmEntry& p : paradigm_entries) names.push_back(p.name);
    return names;
  }
  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name, Check().Required());
    a->Visit("description", &description);
    a->Visit("scenarios", &scenarios, Check().Required());
    a->Visit("paradigms", &paradigm_entries);
    a->Visit("sets", &sets);
    a->Visit("grid", &grid);
    a->Visit("variants", &variants);
    a->Visit("jobs", &jobs, Check().In(1, 256));
    a->Visit("video", &video);
    a->Visit("clips", &clips);
    a->Visit("regress", &regress);
  }
};

}  // namespace asaa::tools

namespace asaa::config {

// SeedList reads a list of integers or a {first, count} map.
template <>
inline void LoadArchive::Read<tools::SeedList>(const detail::Cursor& c, tools::SeedList* field,
                                               const Check& check) {
  bool is_list = true;
  try {
    (void)c.ListSize("integers");
  } catch (const ConfigError&) {
    is_list = false;
  }
  if (is_list) {
    Read(c, &field->values, check);
    return;
  }
  tools::SeedRange r;
  try {
    Read(c, &r, Check());
  } catch (const ConfigError& e) {
    std::string msg = e.what();
    const std::string from = "expected a map";
    const std::size_t k = msg.find(from);
    if (k != std::string::npos) {
      msg.replace(k, from.size(), "expected a list of integers or a map {first, count}");
    }
    throw ConfigError(msg);
  }
  if (r.first > scenarios::kMaxSeed - (r.count - 1))
    c.Throw("expected seeds in [0, " + std::to_string(scenarios::kMaxSeed) + "], got {first: " + std::to_string(r.first) +
            ", count: " + std::to_string(r.count) + "} (last seed " +
            std::to_string(static_cast<long long>(r.first) + r.count - 1) + ")");
  field->values.clear();
  for (int i = 0; i < r.count; ++i) field->values.push_back(r.first + i);
}

// A paradigm: a built-in's name, or a map {name, policy, actuator}.
template <>
inline void LoadArchive::Read<tools::ParadigmEntry>(const detail::Cursor& c, tools::ParadigmEntry* field,
                                                    const Check& /*check*/) {
  static const std::vector<std::string> kBuiltin = {"asaa", "rotating_velocity", "yaw_planned", "yaw_velocity"};
  std::string name;
  bool scalar = true;
  try {
    name = c.ReadString(Check());
  } catch (const ConfigError&) {
    scalar = false;
  }
  if (scalar) {
    if (std::find(kBuiltin.begin(), kBuiltin.end(), name) == kBuiltin.end())
      c.Throw("expected one of \"asaa\", \"rotating_velocity\", \"yaw_planned\", \"yaw_velocity\" or a map "
              "{name, policy, actuator} (a gaze policy of your own), got \"" + name + "\"");
    *field = {name, "", ""};
    return;
  }
  tools::PolicyParadigm p;
  Read(c, &p, Check());
  if (std::find(kBuiltin.begin(), kBuiltin.end(), p.name) != kBuiltin.end())
    c.Throw("name: \"" + p.name + "\" is a built-in paradigm; a policy's runs need a name of their own");
  *field = {p.name, p.policy, p.actuator};
}

template <>
inline void DumpArchive::Write<tools::ParadigmEntry>(const tools::ParadigmEntry& v) {
  if (v.policy.empty()) {
    Write(v.name);
  } else {
    Write(tools::PolicyParadigm{v.name, v.policy, v.actuator});
  }
}

// SeedList dumps as the expanded list.
template <>
inline void DumpArchive::Write<tools::SeedList>(const tools::SeedList& v) {
  Write(v.values);
}

}  // namespace asaa::config
