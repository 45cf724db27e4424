#pragma once
// A sweep: each planned episode (tools/experiment/experiment.hpp) in its own child
// `asaa run` process (tools/experiment/process_pool.hpp), N at a time, resumable and
// shardable, then the summary (tools/experiment/summary.hpp).
//
// A sweep folder DIR holds:
//   DIR/experiment.yaml      the resolved experiment (every field)
//   DIR/plan.csv             the whole run list (index, run_id, scenario, variant, paradigm, seed, config_hash)
//   DIR/sweep.json           what ran where and when (host, cpu, times)
//   DIR/runs/<id>/           one folder per finished run: metrics.json, config.yaml,
//                            stderr.txt, stdout.txt, process.json (wall time, peak memory)
//   DIR/runs/<id>.tmp.<pid>  a run in progress (moved into place when it ends)
//   DIR/summary.csv          one row per run in run-list order (tools/experiment/summary.hpp)
//   DIR/wall_clock.csv       per run: wall_time_s, real_time_factor, process wall time, peak RSS
// Every file is written atomically (sim/io/file.hpp).

#include <iosfwd>
#include <string>
#include <vector>

#include "tools/experiment/experiment.hpp"

namespace asaa::tools {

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
/// before one of those has finished, the mean sim time of its scenario's
/// finished runs (else its timeout times the share of their timeouts the
/// finished runs flew) at the wall seconds per simulated second of all
/// finished runs (so long arena runs are not counted as short street runs,
/// nor runs that end at their goal as runs that time out). A running run
/// counts what it has left.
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

/// Runs a plan (its shard) into options.out_dir; throws std::runtime_error
/// when interrupted (SIGINT/SIGTERM: children killed, finished runs kept) or
/// when DIR already holds runs and resume is off.
SweepResult RunSweep(const SweepPlan& plan, const SweepOptions& options);

/// `asaa sweep EXPERIMENT`'s options as given.
struct SweepRequest {
  std::string experiment;         // experiments/*.yaml
  std::string out;                // DIR; empty: results/<experiment name>
  int jobs = 0;                   // runs at a time; 0: the experiment's
  bool resume = false;            // keep finished runs in DIR
  bool retry_failed = false;      // with resume: redo every failed run
  std::string shard;              // "K/N"; empty: every run
  std::vector<std::string> sets;  // key.path=value overrides of every run
  bool strict = false;            // a run with a warning fails
};

/// `asaa sweep`: loads and plans the experiment, runs it (progress on
/// `progress`) and, when runs failed, says there where their reasons are;
/// throws OptionError for --retry-failed without --resume.
SweepResult SweepExperiment(const SweepRequest& request, std::ostream& progress);

}  // namespace asaa::tools
