// `asaa regress EXPERIMENT.yaml [--baseline FILE] [--jobs N] [--out DIR]
// [--update-baseline]`: exit 1 with a table when collisions regress.

#include <cstdlib>
#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/experiment/regress.hpp"

namespace asaa::tools {

void AddRegressCommand(CLI::App& app) {
  struct Options {
    std::string experiment;
    RegressOptions ro;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "regress", "Run an experiment and compare its collision counts with a baseline (exit 1: regression)");
  cmd->add_option("experiment", opt->experiment, "Experiment file (experiments/ci.yaml)")->required();
  cmd->add_option("--baseline", opt->ro.baseline, "Baseline file (default: experiments/<name>-baseline.json)");
  cmd->add_option("--out", opt->ro.out_dir, "Sweep folder (default: build/regress-<name>)");
  cmd->add_option("--jobs,-j", opt->ro.jobs, "Runs at a time (default: the experiment's)")->check(CLI::Range(1, 256));
  cmd->add_flag("--resume", opt->ro.resume, "Keep finished runs of an interrupted regress in --out");
  cmd->add_flag("--update-baseline", opt->ro.update_baseline, "Rewrite the baseline from this run (deliberately)");
  cmd->add_option("--set", opt->ro.sets, "Override a parameter of every run: key.path=value (repeatable)");
  cmd->callback([opt] {
    const int rc = RunRegress(opt->experiment, opt->ro, std::cout);
    if (rc != 0) {
      std::cout.flush();
      std::exit(rc);  // 1: regression found (main maps errors to 2)
    }
  });
}

}  // namespace asaa::tools
