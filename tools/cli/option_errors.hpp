#pragma once
// The libraries' option errors (tools/experiment/option_error.hpp) as CLI11's:
// "--key: message", "Run with --help for more information.", exit 2.

#include <CLI/CLI.hpp>

#include "tools/experiment/option_error.hpp"

namespace asaa::tools {

/// Calls f(); an OptionError it throws becomes CLI::ValidationError.
template <class F>
void WithOptionErrors(F&& f) {
  try {
    f();
  } catch (const OptionError& e) {
    throw CLI::ValidationError(e.option(), e.what());
  }
}

}  // namespace asaa::tools
