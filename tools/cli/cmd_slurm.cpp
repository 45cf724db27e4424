// `asaa slurm EXPERIMENT.yaml --out DIR [--tasks N] [--cpus-per-task C]
// [--partition P] [--time HH:MM:SS] [--sbatch-arg ARG ...] [--dry-run]` and
// `asaa slurm status DIR`: a sweep as a Slurm array job, one task per shard,
// then a merge + report job (SubmitSlurm in tools/experiment/slurm_submit.hpp;
// tools/experiment/slurm.hpp has the folder layout).

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/experiment/slurm.hpp"
#include "tools/experiment/slurm_submit.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

void AddStatusCommand(CLI::App* slurm) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = slurm->add_subcommand(
      "status", "Runs done, failed and missing per shard of a Slurm sweep folder, from its files alone");
  cmd->add_option("dir", *dir, "The --out folder of `asaa slurm`")->required();
  cmd->callback([dir] { PrintSlurmStatus(fs::path(*dir).lexically_normal().string(), std::cout); });
}

}  // namespace

void AddSlurmCommand(CLI::App& app) {
  auto opt = std::make_shared<SlurmRequest>();
  CLI::App* cmd = app.add_subcommand(
      "slurm",
      "Submit a sweep to Slurm as an array job (task K runs shard K/N) and a merge + report job; "
      "again after tasks died: only the shards with runs missing");
  cmd->add_option("experiment", opt->experiment, "Experiment file (experiments/*.yaml)");
  cmd->add_option("--out", opt->out, "The sweep folder, on a filesystem every node sees");
  cmd->add_option("--tasks", opt->tasks,
                  "Array tasks N, one shard each (default: the earlier submission's, else one per run)");
  cmd->add_option("--cpus-per-task", opt->cpus_per_task, "CPUs per task C: each task runs C runs at a time (default 1)");
  cmd->add_option("--partition", opt->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", opt->time_limit, "Time limit of each task, HH:MM:SS (default: the partition's)");
  cmd->add_option("--sbatch-arg", opt->sbatch_args,
                  "An extra sbatch option for both jobs, as in an #SBATCH line (repeatable), e.g. --sbatch-arg=--account=lab");
  cmd->add_flag("--dry-run", opt->dry_run, "Write and print the scripts, submit nothing");
  AddStatusCommand(cmd);
  cmd->callback([opt, cmd] {
    if (cmd->got_subcommand("status")) return;
    if (opt->experiment.empty()) {
      throw CLI::ValidationError("experiment", "expected an experiment file, e.g. experiments/ci.yaml (or `slurm status DIR`)");
    }
    if (opt->out.empty()) throw CLI::ValidationError("--out", "expected the sweep folder, e.g. --out results/ci-slurm");
    (void)SubmitSlurm(*opt, std::cout);
  });
}

}  // namespace asaa::tools
