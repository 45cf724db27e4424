#pragma once
// The `asaa` subcommands: one function per command file (tools/cmd_<name>.cpp),
// each adding its subcommand (options and callback) to the app. Callbacks
// throw asaa::config::ConfigError / std::exception on bad input; main prints
// `error: <message>` and exits 2 (exit 1 is reserved for "regression found").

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

}  // namespace asaa::tools
