#pragma once
// Batch experiments: the run list of an experiment file, a sweep that runs
// each episode in its own child process (N at a time, resumable, shardable),
// the merge of shard outputs, and the per-run summary (summary.csv).
//
// A sweep folder DIR holds:
//   DIR/experiment.yaml      the resolved experiment (every field)
//   DIR/plan.csv             the whole run list (index, run_id, scenario, variant, paradigm, seed, config_hash)
//   DIR/runs/<id>/           one folder per finished run: metrics.json, config.yaml,
//                            stderr.txt, stdout.txt, process.json (wall time, peak memory)
//   DIR/runs/<id>.tmp.<pid>  a run in progress (renamed into place when it ends)
//   DIR/summary.csv          one row per run in run-list order: run_id, variant, the
//                            metric columns without wall-clock fields (reproducible);
//                            a planned run with no result gets status "missing"
//   DIR/wall_clock.csv       per run: wall_time_s, real_time_factor, process wall time, peak RSS
// Every file is written through a temporary name and a rename.

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "tools/experiment_config.hpp"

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

struct SweepOptions {
  std::string out_dir;
  int jobs = 0;                // 0: the experiment's
  bool resume = false;         // keep finished runs, redo the rest (and runs killed from outside)
  bool retry_failed = false;   // with resume: redo every failed run, deterministic failures too
  int shard_index = 1;         // K of --shard K/N
  int shard_count = 1;         // N
  std::string binary;          // the `asaa` to run children with; empty: /proc/self/exe (this image)
  std::ostream* progress = nullptr;  // progress lines and the table; nullptr: std::cerr
  bool print_table = true;
};

struct SweepResult {
  int total = 0;     // runs of this shard
  int skipped = 0;   // finished before (resume)
  int ran = 0;       // run now
  int failed = 0;    // of all runs of this shard, status "failed"
  double wall_s = 0.0;
};

/// The time now in UTC, "YYYY-MM-DDTHH:MM:SSZ".
std::string UtcNow();

/// What the sweep knows of one of its runs, for the time estimate.
struct RunProgress {
  bool finished = false;
  double wall_s = 0.0;  // finished: its wall time; running: its wall time so far
  double sim_s = 0.0;   // finished: its simulated time
};

/// Wall seconds until the runs end, `jobs` at a time. A run is expected to
/// take the mean wall time of the finished runs of its scenario and variant;
/// before one of those has finished, its timeout at the wall seconds per
/// simulated second of all finished runs (so long arena runs are not
/// counted as short street runs). A running run counts what it has left.
/// Runs skipped by --resume count as finished with no time (left out).
double EstimateRemainingWall(const std::vector<PlannedRun>& runs, const std::vector<RunProgress>& progress,
                             int jobs);

/// What a sweep folder holds for `runs` (a shard's), as `sweep --resume` sees
/// it: done (a result of the current configuration), failed (kept by resume:
/// the run itself failed) and missing (no result, a result of another
/// configuration, or a run killed from outside: resume runs these).
struct FolderState {
  int runs = 0;
  int done = 0;
  int failed = 0;
  int missing = 0;
  std::vector<std::string> missing_ids;
};
FolderState InspectSweepFolder(const std::string& dir, const std::vector<PlannedRun>& runs);

/// plan.csv's text for a run list, and a run list read back from plan.csv
/// (id, scenario name, variant, paradigm, seed, config hash); throws std::runtime_error.
std::string PlanCsv(const std::vector<PlannedRun>& runs);
std::vector<PlannedRun> ReadPlanCsv(const std::string& path);

/// Runs a plan (its shard) into options.out_dir; throws std::runtime_error
/// when interrupted (SIGINT/SIGTERM: children killed, finished runs kept) or
/// when DIR already holds runs and resume is off.
SweepResult RunSweep(const SweepPlan& plan, const SweepOptions& options);

struct MergeResult {
  int total = 0;    // planned runs
  int missing = 0;  // planned runs with a result in no shard (rows with status "missing")
};

/// Joins shard folders into out_dir (copies the run folders that are new or
/// changed, writes summary.csv over the whole plan, a planned run found in no
/// shard as a row with status "missing"); throws when the shards disagree on
/// the plan. With `plan_path` (the plan of `asaa slurm`) the plan comes from
/// that file and a shard folder without plan.csv (its task never started)
/// adds nothing.
MergeResult MergeSweeps(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                        std::ostream& os, const std::string& plan_path = "");

/// One row of summary.csv: the run id, its variant and metric name -> text.
struct SummaryRow {
  std::string run_id;
  std::string variant;
  std::string scenario;  // the run-id stem (scenario name)
  std::string paradigm;
  int seed = 0;
  std::map<std::string, std::string> values;
  [[nodiscard]] double Number(const std::string& key) const;  // NaN when absent or not a number
  [[nodiscard]] bool Failed() const;   // status "failed" or "missing" (or none)
  [[nodiscard]] bool Missing() const;  // status "missing": planned, no result
};

/// The columns of summary.csv: run_id, variant, MetricColumns() less wall-clock.
std::vector<std::string> SummaryColumns();
/// Reads DIR/summary.csv; throws std::runtime_error.
std::vector<SummaryRow> ReadSummary(const std::string& path);
/// Splits a run id into its parts; false when it is not of the form.
bool ParseRunId(const std::string& id, std::string* scenario, std::string* paradigm,
                std::string* variant, int* seed);

/// The table per scenario x variant x paradigm: runs, failed, means.
void PrintSweepTable(const std::vector<SummaryRow>& rows, std::ostream& os);

/// Writes DIR/summary.csv and DIR/wall_clock.csv for `runs` from their
/// folders; returns the rows. A run without a folder holding metrics.json
/// gets a summary row with status "missing" (run id, variant, paradigm, seed,
/// config hash and a failure_reason) and no wall-clock row.
std::vector<SummaryRow> WriteSummary(const std::string& out_dir, const std::vector<PlannedRun>& runs);

/// CSV field quoting (RFC 4180) and parsing (quoted fields may hold commas,
/// quotes and newlines).
std::string CsvField(const std::string& s);
std::vector<std::vector<std::string>> ParseCsv(const std::string& text);

/// Reads a whole file; throws std::runtime_error naming it.
std::string ReadTextFile(const std::string& path);

}  // namespace asaa::tools
