#pragma once
// `asaa run SCENARIO`: one episode of a scenario, with what it leaves behind
// (DIR/metrics.json and the resolved config, a flight trace, a video, stills,
// collision clips) and its one-screen summary. A sweep's runs are this, one
// child process each.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "sim/meters/metrics.hpp"

namespace asaa::tools {

/// `asaa run`'s options as given.
struct RunRequest {
  std::string scenario;           // scenarios/*.yaml, or a run's DIR/config.yaml
  std::string paradigm;           // empty: the file's
  std::string seed = "1";         // an integer in [0, scenarios::kMaxSeed]
  std::string out;                // DIR (metrics.json); empty: no folder
  std::vector<std::string> sets;  // key.path=value overrides
  double duration_s = 0.0;        // stop after this much sim time (s); 0: the task's end
  std::string trace;              // the flight's CSV (10 Hz and every contact); empty: none
  bool quiet = false;             // no summary
  bool video = false;             // DIR/video.mp4
  std::string video_size = "1280x720";   // WxH of the video, stills and clips
  std::string video_view = "chase";      // chase or birdseye
  std::vector<double> still_at;   // DIR/still_<T>.png at these sim times (s)
  int clips = 0;                  // DIR/clips/ for the first N collision encounters
  bool strict = false;            // a run with a warning fails
};

/// The seed option: digits only, at most scenarios::kMaxSeed; throws OptionError("--seed").
std::uint64_t ParseSeed(const std::string& text);

/// Flies the episode with its outputs (every output place proven writable
/// first), prints the summary on `os` unless quiet, and returns its metrics
/// (status failed with --strict and a warning); throws OptionError for an
/// option that cannot be honoured, std::runtime_error when an output could
/// not be written (the others are kept).
sim::RunMetrics RunOne(const RunRequest& request, std::ostream& os);

}  // namespace asaa::tools
