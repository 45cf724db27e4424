#pragma once
// `asaa bench --against BIN`: this build and another one flown side by side,
// pair by pair. A pair is one scenario, seed and paradigm run by both builds
// at the same moment, each in a child process (`asaa run`), one a core on a
// two-core machine, so a shared host's drift slows both alike; pairs run one
// after another. Of each run: its CPU time (user + system, start-up
// included) over its simulated seconds, its map's CPU per depth frame
// (metrics.json timings_us.map) and whether the two runs' metrics.json agree
// on every outcome (a bit-identical change must: same numbers, bit for bit).
// Per scenario and pooled: the paired ratio this / other of CPU per simulated
// second and of the map's time a frame, with a paired bootstrap interval and
// the paired sign-flip test (tools/experiment/stats.hpp). Each pair's row is
// appended to OUT/pairs.csv as it ends, so a stopped comparison keeps what it
// measured; the runs' folders stay in OUT/this and OUT/other.

#include <iosfwd>
#include <string>
#include <vector>

#include "tools/experiment/stats.hpp"

namespace asaa::tools {

struct AgainstRequest {
  std::string against;  // the other build's asaa executable
  std::vector<std::string> scenarios = {"scenarios/street.yaml", "scenarios/arena.yaml"};
  std::vector<std::string> paradigms;  // empty: the four paradigms
  int seeds = 8;                       // seeds 1..seeds of each scenario and paradigm
  double seconds = 40.0;               // every run's task.timeout_s: at most this much sim time (s)
  std::string out = "bench_against";   // pairs.csv and the runs' folders
  std::string json;                    // also write the summary here; empty: no file
};

/// What one run of a pair cost.
struct PairRun {
  double cpu_s = 0.0;   // the process's user + system CPU time, start-up included (s)
  double sim_s = 0.0;   // metrics.json sim_time_s (s)
  double map_us = 0.0;  // metrics.json timings_us.map: the map's CPU per depth frame (us)
  [[nodiscard]] double CpuPerSimS() const { return sim_s > 0.0 ? cpu_s / sim_s : 0.0; }
};

/// One scenario, seed and paradigm, flown by both builds at once.
struct BenchPair {
  std::string scenario;  // the scenario file
  int seed = 0;
  std::string paradigm;
  PairRun other, self;  // --against's build; this one
  // the metrics.json keys both runs wrote whose values differ, timing keys
  // (wall_time_s, real_time_factor, version, timings_us) aside; empty: the same outcomes
  std::vector<std::string> differing;
};

/// A paired ratio this / other over some pairs.
struct PairedRatio {
  std::string scenario;     // a scenario file, or "all"
  int pairs = 0;
  int same_outcomes = 0;    // pairs whose runs agree on every outcome
  double other_cpu_per_sim_s = 0.0, self_cpu_per_sim_s = 0.0;  // sum CPU / sum sim time (s/s)
  Interval cpu;             // sum of the pairs' rates this / other, its bootstrap interval (a ratio)
  SignFlip cpu_test;        // of the rates
  double other_map_us = 0.0, self_map_us = 0.0;  // mean map CPU per frame (us)
  Interval map;             // the same for the map's CPU per frame
  SignFlip map_test;
};

/// The metrics.json keys whose values differ between two runs' files (the
/// timing keys aside; keys only one file has are left out).
std::vector<std::string> DifferingOutcomes(const std::string& metrics_a, const std::string& metrics_b);

/// Per scenario in order of first appearance, then "all" pooled.
std::vector<PairedRatio> SummarisePairs(const std::vector<BenchPair>& pairs);

/// The table of the summaries (a row each, the ratio with its interval and p).
std::string AgainstTable(const std::vector<PairedRatio>& summaries, const AgainstRequest& request);

/// `asaa bench --against`: checks the request (OptionError naming the option),
/// flies every pair, appends each to OUT/pairs.csv, prints the table on `os`
/// and a line per pair on `progress`; the summary in request.json when given.
/// Throws std::runtime_error naming the run when a child fails.
void BenchAgainst(const AgainstRequest& request, std::ostream& os, std::ostream& progress);

}  // namespace asaa::tools
