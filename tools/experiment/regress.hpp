#pragma once
// `asaa regress EXPERIMENT.yaml`: run a (short, seeded) sweep and compare
// its per scenario x paradigm sums of collisions, collisions while moving
// and crashes with a committed baseline (experiments/<name>-baseline.json).
//
// Tolerance (the experiment's `regress:` block, default abs 2, rel 0.5): a
// sum regresses when now > baseline + max(abs, rel * baseline). Runs are
// seeded and bit-reproducible on one machine, but floating point differs
// between CPUs and libm builds, and a closed loop amplifies a last-bit
// difference into another trajectory; a few events either way over a
// group's runs is that noise, doubling is not. Any failed run, and a group
// missing on either side, is always a regression. Fewer events than the
// baseline pass (the table says "better": refresh it with
// --update-baseline when that is deliberate).

#include <iosfwd>
#include <map>
#include <string>
#include <vector>

#include "tools/experiment/experiment_config.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

/// The sums of one group (scenario[/variant]/paradigm).
struct RegressSums {
  int runs = 0;
  int failed = 0;
  double collisions = 0.0;
  double collisions_moving = 0.0;
  double crashes = 0.0;
};

/// Groups named "scenario/paradigm" ("scenario/variant/paradigm" when the
/// variant is not "base").
std::map<std::string, RegressSums> SumGroups(const std::vector<SummaryRow>& rows);

/// The baseline file's text (flat JSON, "group/metric": value).
std::string BaselineJson(const std::string& experiment, const std::map<std::string, RegressSums>& sums);
/// Reads a baseline file; throws std::runtime_error naming it.
std::map<std::string, RegressSums> ReadBaseline(const std::string& path);

struct RegressLine {
  std::string group;
  std::string metric;   // runs, failed, collisions, collisions_moving, crashes
  double baseline = 0.0;
  double now = 0.0;
  double allowed = 0.0;  // the largest value that passes
  std::string verdict;   // "ok", "better", "REGRESSION", "MISSING", "NEW"
  bool regression = false;
};

/// Every group x metric compared.
std::vector<RegressLine> CompareToBaseline(const std::map<std::string, RegressSums>& now,
                                           const std::map<std::string, RegressSums>& baseline,
                                           const RegressTolerance& tolerance);

/// The readable table (group, metric, baseline, now, allowed, verdict); run
/// and failure counts only where they are not ok.
void PrintRegressTable(const std::vector<RegressLine>& lines, std::ostream& os);

struct RegressOptions {
  std::string baseline;     // empty: <experiment dir>/<name>-baseline.json
  std::string out_dir;      // empty: build/regress-<name>
  int jobs = 0;             // 0: the experiment's
  bool resume = false;      // keep finished runs in out_dir (default: start afresh)
  bool update_baseline = false;
  std::vector<std::string> sets;  // appended to every run's overrides
  std::string binary;       // the `asaa` for the runs; empty: this one
};

/// Runs the sweep and the comparison; returns the exit code (0 pass, 1
/// regression). Throws on bad input (a missing baseline without
/// --update-baseline, a bad experiment).
int RunRegress(const std::string& experiment_path, const RegressOptions& options, std::ostream& os);

}  // namespace asaa::tools
