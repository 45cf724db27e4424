// tools/merge: shard folders joined into one summary over the plan (runs
// copied once, a run in no shard listed "missing", shards of another plan
// refused).

#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "sim/io/file.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/experiment/experiment.hpp"
#include "tools/experiment/merge.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

std::vector<PlannedRun> Plan() {
  std::vector<PlannedRun> runs;
  for (int seed = 1; seed <= 3; ++seed) {
    PlannedRun r;
    r.scenario = "street";
    r.variant = "base";
    r.paradigm = "asaa";
    r.seed = seed;
    r.config_hash = "h";
    r.id = "street__asaa__base__s" + std::to_string(seed);
    runs.push_back(r);
  }
  return runs;
}

// a shard folder with plan.csv and a finished run for each of `seeds`
void MakeShard(const std::string& dir, const std::vector<PlannedRun>& plan, const std::vector<int>& seeds) {
  fs::create_directories(dir + "/runs");
  sim::WriteFileAtomic(dir + "/plan.csv", PlanCsv(plan));
  for (int seed : seeds) {
    const PlannedRun& r = plan[static_cast<std::size_t>(seed - 1)];
    fs::create_directories(dir + "/runs/" + r.id);
    sim::RunMetrics m;
    m.paradigm = r.paradigm;
    m.seed = static_cast<std::uint64_t>(seed);
    m.config_hash = r.config_hash;
    m.status = "ok";
    m.collisions = seed;
    sim::WriteFileAtomic(dir + "/runs/" + r.id + "/metrics.json", m.ToJson());
  }
}

TEST(Merge, ShardsJoinIntoOneSummaryAndAMissingRunIsListed) {
  const test::ScratchDir dir("merge_test");
  const std::vector<PlannedRun> plan = Plan();
  MakeShard(dir / "a", plan, {1});
  MakeShard(dir / "b", plan, {2});
  std::ostringstream os;
  const MergeResult r = MergeSweeps(dir / "out", {dir / "a", dir / "b"}, os);
  EXPECT_EQ(r.total, 3);
  EXPECT_EQ(r.missing, 1);
  EXPECT_THAT(os.str(), HasSubstr("(2 copied now)"));
  EXPECT_THAT(os.str(), HasSubstr("1 of 3 runs are in no shard (street__asaa__base__s3)"));
  const std::vector<SummaryRow> rows = ReadSummary(dir / "out/summary.csv");
  ASSERT_EQ(rows.size(), 3u);
  EXPECT_EQ(rows[0].Number("collisions"), 1.0);
  EXPECT_EQ(rows[1].Number("collisions"), 2.0);
  EXPECT_TRUE(rows[2].Missing());
  EXPECT_EQ(sim::ReadTextFile(dir / "out/plan.csv"), PlanCsv(plan));
  // again: nothing new to copy, and no temporary left
  std::ostringstream again;
  (void)MergeSweeps(dir / "out", {dir / "a", dir / "b"}, again);
  EXPECT_THAT(again.str(), HasSubstr("(0 copied now)"));
  for (const auto& e : fs::directory_iterator(dir / "out/runs")) {
    EXPECT_EQ(e.path().filename().string().find(".tmp."), std::string::npos);
  }
}

TEST(Merge, ShardsOfAnotherPlanAreRefused) {
  const test::ScratchDir dir("merge_test_plan");
  const std::vector<PlannedRun> plan = Plan();
  MakeShard(dir / "a", plan, {1});
  MakeShard(dir / "b", {plan[0], plan[1]}, {2});
  std::ostringstream os;
  try {
    (void)MergeSweeps(dir / "out", {dir / "a", dir / "b"}, os);
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("plan.csv differs from"));
  }
}

TEST(Merge, WithAPlanAShardThatNeverStartedAddsNothing) {
  const test::ScratchDir dir("merge_test_unstarted");
  const std::vector<PlannedRun> plan = Plan();
  MakeShard(dir / "a", plan, {1, 2, 3});
  fs::create_directories(dir / "b");
  std::ostringstream os;
  const MergeResult r = MergeSweeps(dir / "out", {dir / "a", dir / "b"}, os, dir / "a/plan.csv");
  EXPECT_EQ(r.missing, 0);
  EXPECT_THAT(os.str(), HasSubstr("has no plan.csv (its task has not started)"));
}

}  // namespace
}  // namespace asaa::tools
