#pragma once
// The process pool behind `asaa sweep`: items run `jobs` at a time, each in
// a child process (sim/io/process.hpp) with its stdout and stderr in files,
// in a process group of its own (a terminal's Ctrl-C reaches only the pool,
// which then stops the children) and killed when the pool's process dies.

#include <cstddef>
#include <functional>
#include <string>
#include <utility>
#include <vector>

namespace asaa::tools {

/// One child of the pool: its command line and where its output goes.
struct PoolTask {
  std::vector<std::string> argv;  // argv[0] a path (not looked up on PATH)
  std::string stdout_path;        // created or truncated
  std::string stderr_path;
};

/// How a child of the pool ended.
struct PoolExit {
  int wait_status = 0;
  double wall_s = 0.0;       // from its start to its end
  double peak_rss_mb = 0.0;  // its peak resident memory (MiB)
  double cpu_s = 0.0;        // its user + system CPU time, start-up included (s)
  std::vector<std::pair<std::size_t, double>> running;  // the items still running: item, wall s so far
};

struct PoolHooks {
  std::function<PoolTask(std::size_t item)> start;                // just before the item's child starts
  std::function<void(std::size_t item, const PoolExit&)> ended;   // after it was waited for
  std::function<void(std::size_t item)> stopped;                  // its child was stopped by an interrupt
};

/// Runs `items` in their order, `jobs` at a time. On SIGINT or SIGTERM no
/// new child starts; the running ones get SIGTERM, SIGKILL after 2 s, and
/// `stopped` once each has ended. Returns that signal, 0 when every item
/// ended. Throws std::runtime_error when a child cannot be started.
int RunPool(const std::vector<std::size_t>& items, int jobs, const PoolHooks& hooks);

}  // namespace asaa::tools
