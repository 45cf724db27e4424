// `asaa config check|dump FILE [--kind K] [--set key.path=value ...]`

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "tools/cli/commands.hpp"
#include "tools/cli/config_kinds.hpp"

namespace asaa::tools {

namespace {

struct ConfigOptions {
  std::string file;
  std::string kind;  // empty: from the folder
  std::vector<std::string> sets;
};

void AddFileOptions(CLI::App* sub, ConfigOptions* o) {
  sub->add_option("file", o->file, "the YAML file")->required();
  sub->add_option("--kind", o->kind, "world, scenario or experiment (default: from the folder)");
  sub->add_option("--set", o->sets, "override a parameter by key path: key.path=value (repeatable)")
      ->allow_extra_args(false);
}

const ConfigKind& KindOf(const ConfigOptions& o) {
  return FindConfigKind(o.kind.empty() ? InferConfigKind(o.file) : o.kind);
}

}  // namespace

void AddConfigCommand(CLI::App& app) {
  CLI::App* config = app.add_subcommand("config", "validate or print a configuration file");
  config->require_subcommand(1);

  auto opts = std::make_shared<ConfigOptions>();
  CLI::App* check = config->add_subcommand("check", "validate FILE strictly; exit 0 when it is ok");
  AddFileOptions(check, opts.get());
  check->callback([opts] {
    const ConfigKind& kind = KindOf(*opts);
    kind.check(opts->file, opts->sets);
    std::cout << opts->file << ": ok (" << kind.name << ")\n";
  });

  auto dump_opts = std::make_shared<ConfigOptions>();
  CLI::App* dump = config->add_subcommand("dump", "print FILE fully resolved: every field, defaults included");
  AddFileOptions(dump, dump_opts.get());
  dump->callback([dump_opts] {
    const ConfigKind& kind = KindOf(*dump_opts);
    std::cout << kind.dump(dump_opts->file, dump_opts->sets);
  });
}

}  // namespace asaa::tools
