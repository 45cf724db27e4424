#pragma once
// The experiment plan: an experiment file loaded strictly, and the run list
// it stands for (scenarios x variants x paradigms x seeds), its shards and
// DIR/plan.csv (index, run_id, scenario, variant, paradigm, seed, config_hash).

#include <string>
#include <vector>

#include "tools/experiment/experiment_config.hpp"

namespace asaa::tools {

/// One planned episode.
struct PlannedRun {
  std::string id;             // <scenario>__<paradigm>__<variant>__s<seed>
  std::string scenario;       // scenario name (run-id stem)
  std::string scenario_file;  // scenario file as the child gets it
  std::string scenario_type;  // task.type ("street", "arena"): metrics.json's "scenario"
  std::string variant;        // "base" when the experiment has no grid or variants
  std::string paradigm;
  int seed = 0;
  std::vector<std::string> sets;  // experiment, scenario, variant, command-line sets, in order
  std::string config_hash;        // of the resolved scenario + world (as the run writes it)
  bool video = false;             // selected by the experiment's video list
  double timeout_s = 0.0;         // the task's timeout: the longest the run can fly (s of sim)
};

struct SweepPlan {
  ExperimentConfig experiment;
  std::string experiment_path;
  std::vector<PlannedRun> runs;  // the deterministic run order
  bool strict = false;           // every run with --strict: a run with warnings fails
};

/// Loads an experiment file strictly (after `sets`, which override the
/// experiment file's own keys) and checks what spans fields (names, empty
/// lists, duplicates); errors are ConfigError `FILE:LINE:COL: key: ...`.
ExperimentConfig LoadExperiment(const std::string& path, const std::vector<std::string>& sets = {});

/// The run list: scenarios (file order) x variants x paradigms x seeds. Every
/// scenario x variant is loaded once with its overrides, so a bad --set fails
/// here (naming the experiment file's line) before anything runs.
/// `run_sets` are appended to every run's overrides (`asaa sweep --set`).
SweepPlan PlanSweep(const ExperimentConfig& experiment, const std::string& experiment_path,
                    const std::vector<std::string>& run_sets = {});

/// The variants of an experiment: name -> overrides, in order ("base" alone
/// when it has neither grid nor variants).
std::vector<ExperimentVariant> ExpandVariants(const ExperimentConfig& experiment);

/// Shard K of N (1-based): the runs whose index i has i % N == K - 1.
std::vector<PlannedRun> ShardRuns(const std::vector<PlannedRun>& runs, int k, int n);
/// Parses "K/N"; throws std::invalid_argument.
void ParseShard(const std::string& text, int* k, int* n);

/// plan.csv's text for a run list, and a run list read back from plan.csv
/// (id, scenario name, variant, paradigm, seed, config hash); throws std::runtime_error.
std::string PlanCsv(const std::vector<PlannedRun>& runs);
std::vector<PlannedRun> ReadPlanCsv(const std::string& path);

}  // namespace asaa::tools
