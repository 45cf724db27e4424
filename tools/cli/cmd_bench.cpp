// `asaa bench [--json FILE]`: the paper's Table Tabel:TimeConsumption (Intel
// Atom x7) beside our timings for the same work, plus render-only frames/s,
// the closed-loop real-time factor on the street with `asaa` and that loop's
// CPU split per module, then the street and arena loops' CPU per simulated
// second for each map.free_space beside their render-only bound (Bench in
// tools/bench/bench.hpp).
// `asaa bench --scaling [--json FILE] [--plot PNG]`: how the loop's CPU per
// simulated second, per module, grows with the pedestrians, the image size
// and the map size, one short episode per point (RunScalingStudy in
// tools/bench/scaling.hpp).

#include <iostream>
#include <memory>
#include <string>

#include <CLI/CLI.hpp>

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
  cmd->callback([opt] {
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
