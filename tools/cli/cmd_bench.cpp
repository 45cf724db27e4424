// `asaa bench [--json FILE]`: the paper's Table Tabel:TimeConsumption (Intel
// Atom x7) beside our timings for the same work, plus render-only frames/s,
// the closed-loop real-time factor on the street with `asaa` and that loop's
// CPU split per module, then the street and arena loops' CPU per simulated
// second for each map.free_space beside their render-only bound (Bench in
// tools/bench/bench.hpp).
// `asaa bench --against BIN [--out DIR]`: this build and another flown side
// by side, pair by pair, their paired CPU ratios (BenchAgainst in
// tools/bench/against.hpp).
// `asaa bench --scaling [--json FILE] [--plot PNG]`: how the loop's CPU per
// simulated second, per module, grows with the pedestrians, the image size
// and the map size, one short episode per point (RunScalingStudy in
// tools/bench/scaling.hpp).

#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

#include "tools/bench/against.hpp"
#include "tools/bench/bench.hpp"
#include "tools/bench/scaling.hpp"
#include "tools/cli/commands.hpp"
#include "tools/cli/option_errors.hpp"

namespace asaa::tools {

void AddBenchCommand(CLI::App& app) {
  struct Options {
    BenchRequest bench;
    bool scaling = false;
    ScalingRequest sc;
    AgainstRequest against;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand("bench", "Per-module timings beside the paper's Table, render bound, real-time factor, the loop's CPU split; --scaling: its growth with the work");
  cmd->add_option("--json", opt->bench.json, "Also write the figures to this JSON file");
  cmd->add_option("--scenario", opt->bench.scenario, "Scenario for the render, closed-loop and scaling figures")->default_val(opt->bench.scenario);
  cmd->add_option("--seconds", opt->bench.seconds, "Sim time of each of the three closed-loop runs (s)")->default_val(20.0)->check(CLI::PositiveNumber);
  cmd->add_option("--loops", opt->bench.loop_scenarios, "Scenarios of the loops' CPU per simulated second")->default_val(opt->bench.loop_scenarios);
  cmd->add_option("--free-space", opt->bench.free_spaces, "map.free_space values each loop runs with")->default_val(opt->bench.free_spaces);
  cmd->add_flag("--scaling", opt->scaling, "Instead: the loop's CPU per sim second, per module, against pedestrians, image size and map size");
  cmd->add_option("--scaling-seconds", opt->sc.seconds, "--scaling: sim time of each episode (s)")->default_val(3.0)->check(CLI::PositiveNumber);
  cmd->add_option("--reps", opt->sc.reps, "--scaling: episodes per point (the median by CPU time is kept)")->default_val(3)->check(CLI::Range(1, 99));
  cmd->add_option("--pedestrians", opt->sc.pedestrians, "--scaling: pedestrian counts (world.density_scale times the world's groups)")->default_val(opt->sc.pedestrians);
  cmd->add_option("--images", opt->sc.images, "--scaling: image sizes WxH (camera.width, camera.height)")->default_val(opt->sc.images);
  cmd->add_option("--maps", opt->sc.maps, "--scaling: map voxels per axis, powers of two (map.size_log2)")->default_val(opt->sc.maps);
  cmd->add_option("--plot", opt->sc.plot, "--scaling: write the figure here (default: the --json path with .png, else bench_scaling.png)");
  CLI::Option* against = cmd->add_option("--against", opt->against.against, "Instead: fly this build and the asaa executable BIN side by side, pair by pair (the --loops scenarios x --paradigms x --pair-seeds), their paired CPU ratios");
  cmd->add_option("--paradigms", opt->against.paradigms, "--against: paradigms of the pairs (default: the four)")->needs(against);
  cmd->add_option("--pair-seeds", opt->against.seeds, "--against: seeds 1..N of each scenario and paradigm")->default_val(opt->against.seeds)->check(CLI::Range(1, 1000))->needs(against);
  cmd->add_option("--pair-seconds", opt->against.seconds, "--against: each run's task.timeout_s (s)")->default_val(opt->against.seconds)->check(CLI::PositiveNumber)->needs(against);
  cmd->add_option("--out", opt->against.out, "--against: folder of pairs.csv and the runs")->default_val(opt->against.out)->needs(against);
  cmd->callback([opt] {
    if (!opt->against.against.empty()) {
      if (opt->scaling) throw CLI::ValidationError("--against", "not with --scaling");
      opt->against.scenarios = opt->bench.loop_scenarios;
      opt->against.json = opt->bench.json;
      WithOptionErrors([&] { BenchAgainst(opt->against, std::cout, std::cerr); });
      return;
    }
    if (!opt->scaling) {
      Bench(opt->bench, std::cout);
      return;
    }
    opt->sc.scenario = opt->bench.scenario;
    opt->sc.json = opt->bench.json;
    WithOptionErrors([&] { RunScalingStudy(opt->sc, std::cout, std::cerr); });
  });
}

}  // namespace asaa::tools
