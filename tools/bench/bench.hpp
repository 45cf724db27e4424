#pragma once
// `asaa bench`: the paper's Table Tabel:TimeConsumption (Intel Atom x7)
// beside our timings for the same work, plus render-only frames/s, the
// closed-loop real-time factor on the street with `asaa` and that loop's CPU
// split per module (core/module_timer.hpp), all on the thread's CPU time.

#include <iosfwd>
#include <string>
#include <vector>

#include "core/module_timer.hpp"

namespace asaa::tools {

/// What `asaa bench` measures on: the scenario and the closed loop's length.
struct BenchRequest {
  std::string scenario = "scenarios/street.yaml";  // the render and closed-loop figures' scenario
  double seconds = 20.0;  // sim time of each of the three closed-loop runs (s)
  std::string json;       // also write the figures here; empty: no file
  // the loops of the figure that matters: each scenario with each map.free_space
  std::vector<std::string> loop_scenarios = {"scenarios/street.yaml", "scenarios/arena.yaml"};
  std::vector<std::string> free_spaces = {"rays", "projective"};
};

/// One loop of the figure that matters: a scenario's closed loop (asaa,
/// seed 1) with one map.free_space, beside the render-only bound of the
/// same scenario measured in the same run.
struct LoopFigure {
  std::string scenario;            // the scenario file
  std::string free_space;          // map.free_space
  double cpu_per_sim_s = 0;        // the loop thread's CPU s per simulated s (median of 3 runs)
  double render_cpu_per_sim_s = 0;  // rendering alone: a simulated second's captures, CPU s
  double map_ms_per_frame = 0;     // the map's CPU per depth frame in the median run (ms)
  /// The loop's speed as a share of the render-only bound's.
  [[nodiscard]] double BoundShare() const { return cpu_per_sim_s > 0 ? render_cpu_per_sim_s / cpu_per_sim_s : 0; }
};

/// The figures of one `asaa bench`.
struct BenchResult {
  double sud_us = 0, gaze_us = 0, tracker_ms = 0, map_ms = 0, planner_ms = 0;  // CPU time per call
  double render_fps = 0;        // render-only frames per CPU second
  double real_time_factor = 0;  // sim time / wall time of the closed loop (median of 3)
  double render_bound_ratio = 0;  // the loop's CPU real-time factor over the render-only one
  double cpu_real_time_factor = 0;  // sim time / the loop thread's CPU time
  double camera_hz = 30;
  core::ModuleCpu loop_cpu;  // the CPU split of the closed-loop run of median speed
  double loop_sim_s = 0;  // its sim time (s)
  std::vector<LoopFigure> loops;  // BenchRequest::loop_scenarios x free_spaces
};

/// Times each module on the scenario's parameters, then the closed loop
/// (`seconds` of sim time, three times), then the loops of the request.
BenchResult RunBench(const BenchRequest& request);

/// `asaa bench`: RunBench, its table beside the paper's and the loop's CPU
/// split on `os`, and the figures in request.json when given.
void Bench(const BenchRequest& request, std::ostream& os);

/// The 1-minute load average (shared machines: say how loaded it was); -1 when unknown.
double LoadAverage();

/// {"map": ms, ..., "total": ms}: a closed loop's CPU ms per simulated second.
std::string LoopSplitJson(const core::ModuleCpu& c, double sim_s);

}  // namespace asaa::tools
