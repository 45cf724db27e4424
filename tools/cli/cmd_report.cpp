// `asaa report DIR`: DIR/summary.md (means with bootstrap intervals, paired
// changes against yaw_velocity), DIR/figures/*.png and DIR/report.html (the
// same, the paper's claims beside ours, every collision with its clip) from
// DIR/summary.csv; prints the path of report.html.

#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/report/report.hpp"

namespace asaa::tools {

void AddReportCommand(CLI::App& app) {
  struct Options {
    std::string dir;
    int resamples = 4000;
    std::uint64_t seed = 1;
    bool no_figures = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("report", "Write DIR/summary.md, DIR/figures/*.png and DIR/report.html from a sweep's summary.csv");
  cmd->add_option("dir", opt->dir, "Sweep output folder")->required();
  cmd->add_option("--resamples", opt->resamples, "Bootstrap resamples")->default_val(4000)->check(CLI::Range(100, 1000000));
  cmd->add_option("--seed", opt->seed, "Seed of the bootstrap")->default_val(1);
  cmd->add_flag("--no-figures", opt->no_figures, "Skip the PNG figures");
  cmd->callback([opt] {
    ReportOptions ro;
    ro.bootstrap.resamples = opt->resamples;
    ro.bootstrap.seed = opt->seed;
    ro.figures = !opt->no_figures;
    Report(opt->dir, ro, std::cout, std::cerr);
  });
}

}  // namespace asaa::tools
