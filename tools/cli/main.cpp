// `asaa`: the ASAA-Sim command line. Exit codes: 0 ok, 1 regression found
// (asaa regress), 2 bad input or any other error.

#include <exception>
#include <iostream>
#include <string>

#include <CLI/CLI.hpp>

#include "scenarios/revision.hpp"
#include "sim/config/yaml_config.hpp"
#include "tools/cli/commands.hpp"
#include "tools/python/python_policy.hpp"


int main(int argc, char** argv) {
  asaa::tools::RegisterPythonPolicies();  // path/to/file.py:Class policies
  CLI::App app{"ASAA-Sim: active sensing for agile avoidance, in simulation"};
  app.set_version_flag("--version", std::string("asaa ") + asaa::GitRevision());
  app.require_subcommand(1);
  asaa::tools::AddConfigCommand(app);
  asaa::tools::AddRunCommand(app);
  asaa::tools::AddBenchCommand(app);
  asaa::tools::AddSweepCommand(app);
  asaa::tools::AddMergeCommand(app);
  asaa::tools::AddReportCommand(app);
  asaa::tools::AddRegressCommand(app);
  asaa::tools::AddSlurmCommand(app);
  try {
    app.parse(argc, argv);  // subcommand callbacks run inside parse
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);  // prints help/version/usage errors
    return rc == 0 ? 0 : 2;
  } catch (const asaa::config::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
