#pragma once
// Submitting a sweep to Slurm (`asaa slurm EXPERIMENT --out DIR ...`): the
// options checked, the plan checked whole, an earlier submission into DIR
// continued (the same plan and shards, only the shards with runs missing),
// DIR's files written (tools/experiment/slurm.hpp has the layout), then
// `sbatch` of the array job and of the merge + report job, or with dry_run the
// scripts printed and nothing submitted.

#include <iosfwd>
#include <string>
#include <vector>

#include "tools/experiment/slurm.hpp"

namespace asaa::tools {

/// `asaa slurm`'s options as given on the command line (checked by SubmitSlurm).
struct SlurmRequest {
  std::string experiment;                // experiments/*.yaml, relative to the working folder or absolute
  std::string out;                       // DIR, on a filesystem every node sees
  std::string tasks;                     // N; empty: the earlier submission's, else one per run
  std::string cpus_per_task = "1";       // C
  std::string partition;                 // empty: the cluster's default
  std::string time_limit;                // HH:MM:SS; empty: the partition's default
  std::vector<std::string> sbatch_args;  // extra sbatch options for both jobs, in order
  bool dry_run = false;                  // write and print the scripts, submit nothing
};

/// What a submission did.
struct SlurmSubmitResult {
  SlurmJob job;              // what the two scripts were made from
  std::vector<int> shards;   // the shards (K) that had runs missing, the array's tasks
  bool submitted = false;    // false: a dry run
  SlurmSubmission submission;  // the row appended to DIR/slurm/submissions.csv (when submitted)
};

/// Checks `request`, writes DIR's files and submits the jobs (`sbatch` and
/// `squeue` on PATH), telling `os` what it does; throws std::invalid_argument
/// ("--key: expected ..., got \"...\"") on a bad option, std::runtime_error
/// when DIR holds another sweep, when jobs of an earlier submission still run
/// or when sbatch fails (a queued array job is recorded first).
SlurmSubmitResult SubmitSlurm(const SlurmRequest& request, std::ostream& os);

}  // namespace asaa::tools
