#pragma once
// a fixture of the tools/ arrow check: bench/ sees experiment/ only
#include "tools/report/report.hpp"
#include "tools/cli/commands.hpp"
#include "tools/experiment/experiment.hpp"  // allowed
