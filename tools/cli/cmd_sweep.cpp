// `asaa sweep EXPERIMENT.yaml --jobs N --out DIR [--resume] [--shard K/N]`
// and `asaa merge --out DIR [--plan FILE] SHARD_DIR...`: batch runs, one child process
// each (see tools/experiment/sweep.hpp for the folder layout).

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/cli/option_errors.hpp"
#include "tools/experiment/merge.hpp"
#include "tools/experiment/sweep.hpp"

namespace asaa::tools {

void AddSweepCommand(CLI::App& app) {
  auto opt = std::make_shared<SweepRequest>();
  CLI::App* cmd = app.add_subcommand(
      "sweep", "Run every episode of an experiment, each in its own process, into DIR/runs and DIR/summary.csv");
  cmd->add_option("experiment", opt->experiment, "Experiment file (experiments/*.yaml)")->required();
  cmd->add_option("--out", opt->out, "Output folder (default: results/<experiment name>)");
  cmd->add_option("--jobs,-j", opt->jobs, "Runs at a time (default: the experiment's `jobs`)")
      ->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", opt->resume,
                "Keep finished runs in DIR, redo unfinished ones and those killed from outside (a signal: SIGKILL, out of memory, ...)");
  cmd->add_flag("--retry-failed", opt->retry_failed, "With --resume: redo every failed run, bad configurations too");
  cmd->add_option("--shard", opt->shard,
                  "Run only slice K of N (runs i with i % N == K-1); join shard folders with `asaa merge`");
  cmd->add_option("--set", opt->sets, "Override a parameter of every run: key.path=value (repeatable)");
  cmd->add_flag("--strict", opt->strict, "A run with a warning (a module switched off, a stream stopped) fails");
  cmd->callback([opt] {
    SweepResult r;
    WithOptionErrors([&] { r = SweepExperiment(*opt, std::cerr); });
    if (r.failed > 0) {
      std::cerr.flush();
      std::exit(1);  // 1: runs failed (main maps errors to 2)
    }
  });
}

void AddMergeCommand(CLI::App& app) {
  struct Options {
    std::string out;
    std::string plan;
    std::vector<std::string> shards;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "merge", "Join the folders of `asaa sweep --shard K/N` runs into one sweep folder with summary.csv");
  cmd->add_option("--out", opt->out, "The merged sweep folder")->required();
  cmd->add_option("shards", opt->shards, "Shard output folders")->required();
  cmd->add_option("--plan", opt->plan,
                  "The plan to merge against (DIR/plan.csv of `asaa slurm`); shard folders without plan.csv then add nothing");
  cmd->callback([opt] {
    const MergeResult r = MergeSweeps(opt->out, opt->shards, std::cerr, opt->plan);
    if (r.missing > 0) {
      std::cerr.flush();
      std::exit(1);  // 1: runs have no result (main maps errors to 2)
    }
  });
}

}  // namespace asaa::tools
