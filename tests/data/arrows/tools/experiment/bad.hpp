#pragma once
// a fixture of the tools/ arrow check: experiment/ may not see what sits on it
#include "tools/report/report.hpp"
#include "tools/bench/bench.hpp"
#include "tools/cli/commands.hpp"
#include "tools/experiment/sweep.hpp"  // allowed
