#pragma once
// `asaa bench --scaling`: how the loop's CPU per simulated second, per
// module, grows with the pedestrians, the image size and the map size, one
// short episode per point (street, asaa, seed 1), as a table, a JSON file and
// a figure (tools/bench/bench_figure.py).

#include <iosfwd>
#include <string>
#include <vector>

#include "sim/config/world_config.hpp"
#include "core/module_timer.hpp"
#include "tools/experiment/option_error.hpp"

namespace asaa::tools {

/// What `asaa bench --scaling` asks for (the lists as given: comma-separated).
struct ScalingRequest {
  std::string scenario = "scenarios/street.yaml";
  std::string pedestrians = "0,10,30,100,300";  // pedestrian counts (world.density_scale)
  std::string images = "160x120,320x240,640x480";  // image sizes WxH
  std::string maps = "32,64,128";  // map voxels per axis, powers of two
  double seconds = 3.0;  // sim time of each episode (s)
  int reps = 3;          // episodes per point (the median by CPU time is kept)
  std::string json;      // the JSON file; empty: the plot's path with .json
  std::string plot;      // the figure; empty: the JSON path with .png, else bench_scaling.png
};

/// One point of the study: an axis, its value and the overrides that give it.
struct ScalingPoint {
  std::string axis;   // "pedestrians", "image" or "map"
  std::string value;  // as requested: "30", "320x240", "64"
  std::vector<std::string> sets;
  int pedestrians = 0, width = 0, height = 0, map_voxels = 0;  // what the run flew
  double sim_s = 0.0;
  core::ModuleCpu cpu;  // of the repetition with the median CPU time
};

/// The points of the three axes, each against the scenario's defaults
/// elsewhere; throws OptionError on a list it cannot fly.
std::vector<ScalingPoint> ScalingPoints(const ScalingRequest& r, const sim::WorldConfig& world);

/// Flies every point `reps` times for `seconds` of sim time, a line on `progress` per point.
void RunScaling(const ScalingRequest& r, std::vector<ScalingPoint>* points, std::ostream& progress);

/// `asaa bench --scaling`: the points flown, their table on `os`, the JSON
/// file and the figure (what was written on `os`, progress on `progress`).
void RunScalingStudy(const ScalingRequest& request, std::ostream& os, std::ostream& progress);

}  // namespace asaa::tools
