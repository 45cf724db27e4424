#pragma once
// A sweep as a Slurm array job (`asaa slurm`): the two batch scripts, the
// submission record, and the state of a submitted sweep read from its files.
//
// A Slurm sweep folder DIR holds, beside what `asaa merge` and `asaa report`
// write there (runs/, summary.csv, summary.md, ...):
//   DIR/plan.csv                the whole run list (as a sweep's)
//   DIR/shards/K/               the sweep folder of array task K (`sweep --shard K/N`)
//   DIR/slurm/asaa              the binary built at submission (tasks never build)
//   DIR/slurm/array.sbatch      the array of N tasks: task K runs shard K/N
//   DIR/slurm/merge.sbatch      merge + report into DIR (after the array: afterany)
//   DIR/slurm/slurm.json        experiment, tasks, CPUs per task, working folder
//   DIR/slurm/submissions.csv   one row per submission: time, array job, its tasks, merge job
//   DIR/slurm/logs/             the jobs' output (array-<job>_<task>.out, merge-<job>.out)

#include <iosfwd>
#include <string>
#include <vector>

#include "tools/experiment/sweep.hpp"

namespace asaa::tools {

/// What the two scripts are made from (every path absolute).
struct SlurmJob {
  std::string experiment_name;
  std::string experiment_path;  // as given, relative to workdir or absolute
  std::string workdir;          // the tasks' working folder (the submitting shell's)
  std::string out_dir;          // DIR
  std::string binary;           // DIR/slurm/asaa
  int tasks = 1;                // N
  int cpus_per_task = 1;        // C: `sweep --jobs C` in each task
  std::string partition;        // empty: the cluster's default
  std::string time_limit;       // HH:MM:SS; empty: the partition's default
  std::vector<std::string> sbatch_args;  // extra `#SBATCH` options, in order
};

/// DIR/slurm/array.sbatch: `#SBATCH --array=1-N`; task K runs
/// `BINARY sweep EXPERIMENT --shard K/N --jobs C --out DIR/shards/K --resume`.
std::string ArraySbatch(const SlurmJob& job);
/// DIR/slurm/merge.sbatch: `merge --plan DIR/plan.csv` of every shard into
/// DIR, then `report DIR`; exits 1 when runs have no result.
std::string MergeSbatch(const SlurmJob& job);

/// Checks `asaa slurm`'s options; throws std::invalid_argument
/// "--key: expected ..., got \"...\"".
void CheckSlurmTime(const std::string& text);     // HH:MM:SS, minutes and seconds < 60
void CheckSlurmWord(const std::string& key, const std::string& text);  // no whitespace or quotes, not empty
/// Parses a positive integer option (`--tasks`, `--cpus-per-task`).
int ParsePositive(const std::string& key, const std::string& text, int max);

/// The job id in `sbatch --parsable` output ("123" or "123;cluster"); throws.
std::string ParseSbatchJobId(const std::string& output);

/// DIR/slurm/slurm.json: the submission's fixed choices.
struct SlurmRecord {
  std::string experiment_path;
  std::string experiment_name;
  std::string workdir;
  int tasks = 0;
  int cpus_per_task = 0;
};
std::string SlurmRecordJson(const SlurmRecord& r);
/// Reads DIR/slurm/slurm.json; false when there is none; throws when unreadable.
bool ReadSlurmRecord(const std::string& dir, SlurmRecord* r);

/// One row of DIR/slurm/submissions.csv.
struct SlurmSubmission {
  std::string time_utc;     // ISO 8601
  std::string array_job;    // empty when every shard was complete
  std::string array_tasks;  // "1-3", "2,3"
  std::string merge_job;
};
std::vector<SlurmSubmission> ReadSubmissions(const std::string& dir);
void AppendSubmission(const std::string& dir, const SlurmSubmission& s);

/// Task indices as Slurm's --array takes them: {1,2,3} -> "1-3", {2,4,5} -> "2,4-5".
std::string ArrayIndexList(const std::vector<int>& tasks);

/// The state of every shard of DIR (from DIR/plan.csv, DIR/slurm/slurm.json
/// and the shard folders alone, no scheduler query).
struct ShardState {
  int shard = 0;         // K
  bool started = false;  // DIR/shards/K/plan.csv exists
  FolderState state;
};
std::vector<ShardState> SlurmShardStates(const std::string& dir);

/// `asaa slurm status DIR`: the table of runs done, failed and missing per
/// shard, the merged summary and the submissions; throws when DIR is not a
/// Slurm sweep folder.
void PrintSlurmStatus(const std::string& dir, std::ostream& os);

}  // namespace asaa::tools
