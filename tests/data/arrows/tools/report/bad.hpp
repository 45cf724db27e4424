#pragma once
// a fixture of the tools/ arrow check: report/ sees experiment/ only
#include "tools/bench/bench.hpp"
#include "tools/cli/commands.hpp"
#include "tools/experiment/summary.hpp"  // allowed
