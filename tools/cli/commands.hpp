#pragma once
// The `asaa` subcommands: one function per command file (tools/cli/cmd_<name>.cpp),
// each adding its subcommand (options and callback) to the app; a callback
// calls one function of the command's library (tools/experiment, tools/report,
// tools/bench). Callbacks throw asaa::config::ConfigError / std::exception on
// bad input; main prints `error: <message>` and exits 2 (exit 1 is reserved
// for "regression found").

namespace CLI {
class App;
}  // namespace CLI

namespace asaa::tools {

/// `asaa config check|dump FILE [--kind K] [--set key=value ...]`.
void AddConfigCommand(CLI::App& app);
/// `asaa run SCENARIO --paradigm P --seed N --out DIR [--set ...]`.
void AddRunCommand(CLI::App& app);
/// `asaa bench [--json FILE]`.
void AddBenchCommand(CLI::App& app);

/// `asaa sweep EXPERIMENT.yaml --jobs N --out DIR [--resume] [--shard K/N]`.
void AddSweepCommand(CLI::App& app);
/// `asaa merge --out DIR SHARD_DIR...` (joins `sweep --shard` outputs).
void AddMergeCommand(CLI::App& app);
/// `asaa report DIR` (summary.md with bootstrap intervals, figures/*.png).
void AddReportCommand(CLI::App& app);
/// `asaa slurm EXPERIMENT.yaml --out DIR [--tasks N] ...` and `asaa slurm status DIR`.
void AddSlurmCommand(CLI::App& app);
/// `asaa regress EXPERIMENT.yaml [--baseline F] [--update-baseline]` (exit 1: regression).
void AddRegressCommand(CLI::App& app);

}  // namespace asaa::tools
