// tools/process_pool: items run at most `jobs` at a time, each child's
// output in its files, every item ended once with its exit status; an
// interrupt stops the running children and starts no more.

#include <csignal>
#include <algorithm>
#include <fstream>
#include <map>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "tools/experiment/process_pool.hpp"

namespace asaa::tools {
namespace {

std::string Slurp(const std::string& path) {
  std::ifstream in(path);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(ProcessPool, EveryItemEndsOnceWithItsStatusAndOutput) {
  const test::ScratchDir dir("process_pool_test");
  const std::vector<std::size_t> items = {0, 1, 2, 3, 4};
  std::map<std::size_t, int> status;
  std::size_t most_running = 0;
  PoolHooks hooks;
  hooks.start = [&](std::size_t i) {
    const std::string script = "echo item " + std::to_string(i) + "; echo oops >&2; sleep 0.1; exit " +
                               std::to_string(i);
    return PoolTask{{"/bin/sh", "-c", script}, dir / (std::to_string(i) + ".out"),
                    dir / (std::to_string(i) + ".err")};
  };
  hooks.ended = [&](std::size_t i, const PoolExit& e) {
    EXPECT_EQ(status.count(i), 0u);
    status[i] = e.wait_status;
    most_running = std::max(most_running, e.running.size() + 1);
    EXPECT_GT(e.wall_s, 0.0);
    EXPECT_GT(e.peak_rss_mb, 0.0);
  };
  hooks.stopped = [&](std::size_t) { ADD_FAILURE() << "nothing was interrupted"; };
  EXPECT_EQ(RunPool(items, 2, hooks), 0);
  ASSERT_EQ(status.size(), items.size());
  for (std::size_t i : items) {
    EXPECT_TRUE(WIFEXITED(status[i]));
    EXPECT_EQ(WEXITSTATUS(status[i]), static_cast<int>(i));
    EXPECT_EQ(Slurp(dir / (std::to_string(i) + ".out")), "item " + std::to_string(i) + "\n");
    EXPECT_EQ(Slurp(dir / (std::to_string(i) + ".err")), "oops\n");
  }
  EXPECT_LE(most_running, 2u);
}

// a child's CPU time is its own: a busy one-thread child used some, never
// more than its wall time; a sleeping one almost none of its wall time
TEST(ProcessPool, EachChildsCpuTimeIsItsOwn) {
  const test::ScratchDir dir("process_pool_test_cpu");
  std::map<std::size_t, PoolExit> exits;
  PoolHooks hooks;
  hooks.start = [&](std::size_t i) {
    const std::string script = i == 0 ? "i=0; while [ $i -lt 100000 ]; do i=$((i+1)); done" : "sleep 0.4";
    return PoolTask{{"/bin/sh", "-c", script}, dir / "out.txt", dir / "err.txt"};
  };
  hooks.ended = [&](std::size_t i, const PoolExit& e) { exits[i] = e; };
  hooks.stopped = [&](std::size_t) { ADD_FAILURE() << "nothing was interrupted"; };
  ASSERT_EQ(RunPool({0, 1}, 2, hooks), 0);
  ASSERT_EQ(exits.size(), 2u);
  EXPECT_GT(exits[0].cpu_s, 0.0);
  EXPECT_LE(exits[0].cpu_s, exits[0].wall_s + 0.02);  // clocks of 10 ms ticks at worst
  EXPECT_LT(exits[1].cpu_s, 0.5 * exits[1].wall_s);
}

TEST(ProcessPool, AnInterruptStopsTheRunningChildrenAndStartsNoMore) {
  const test::ScratchDir dir("process_pool_test_stop");
  std::set<std::size_t> started, stopped;
  PoolHooks hooks;
  hooks.start = [&](std::size_t i) {
    started.insert(i);
    if (started.size() == 2) std::raise(SIGTERM);  // as if the user stopped the sweep
    return PoolTask{{"/bin/sh", "-c", "sleep 30"}, dir / "out.txt", dir / "err.txt"};
  };
  hooks.ended = [&](std::size_t, const PoolExit&) { ADD_FAILURE() << "no child ends by itself"; };
  hooks.stopped = [&](std::size_t i) { stopped.insert(i); };
  EXPECT_EQ(RunPool({0, 1, 2, 3}, 2, hooks), SIGTERM);
  EXPECT_EQ(started, (std::set<std::size_t>{0, 1}));
  EXPECT_EQ(stopped, started);
}

TEST(ProcessPool, ABinaryThatCannotRunEndsWith127AndSaysSo) {
  const test::ScratchDir dir("process_pool_test_exec");
  int status = 0;
  PoolHooks hooks;
  hooks.start = [&](std::size_t) { return PoolTask{{"/nonexistent/asaa", "run"}, dir / "o", dir / "e"}; };
  hooks.ended = [&](std::size_t, const PoolExit& e) { status = e.wait_status; };
  hooks.stopped = [](std::size_t) {};
  EXPECT_EQ(RunPool({0}, 1, hooks), 0);
  EXPECT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 127);
  EXPECT_EQ(Slurp(dir / "e"), "asaa sweep: cannot execute the run binary\n");
}

}  // namespace
}  // namespace asaa::tools
