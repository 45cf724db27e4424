#pragma once
// What a run leaves in its folder: metrics.json and the resolved config.

#include <iosfwd>
#include <string>

#include "scenarios/episode.hpp"
#include "sim/meters/metrics.hpp"

namespace asaa::tools {

/// Writes DIR/metrics.json and DIR/config.yaml (atomically, creating DIR).
void WriteRunOutput(const std::string& dir, const scenarios::LoadedScenario& sc,
                    const sim::RunMetrics& m);

/// Creates the folders up to `file` and proves that a file can be written
/// there (a probe written and removed), before any work starts. Throws
/// std::runtime_error naming `option` and the reason.
void ProveWritable(const std::string& file, const std::string& option);

/// The one-screen summary of a run.
void PrintRunSummary(const sim::RunMetrics& m, std::ostream& os);

}  // namespace asaa::tools
