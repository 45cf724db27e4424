// tools/summary: summary.csv written from run folders (a row per planned
// run, "missing" for one without a result, wall clock apart) and read back;
// run ids; the table.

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
#include "tools/experiment/summary.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

PlannedRun Planned(const std::string& paradigm, int seed) {
  PlannedRun r;
  r.scenario = "street";
  r.variant = "base";
  r.paradigm = paradigm;
  r.seed = seed;
  r.config_hash = "abc";
  r.id = "street__" + paradigm + "__base__s" + std::to_string(seed);
  return r;
}

// a run folder with a metrics.json of `collisions` and the wall clock `wall_s`
void WriteRun(const std::string& out, const PlannedRun& r, int collisions, double wall_s) {
  fs::create_directories(out + "/runs/" + r.id);
  sim::RunMetrics m;
  m.scenario = "street";
  m.paradigm = r.paradigm;
  m.seed = static_cast<std::uint64_t>(r.seed);
  m.config_hash = r.config_hash;
  m.status = "ok";
  m.collisions = collisions;
  m.mean_speed_mps = 1.25;
  m.wall_time_s = wall_s;
  sim::WriteFileAtomic(out + "/runs/" + r.id + "/metrics.json", m.ToJson());
}

TEST(Summary, WrittenRowsReadBackWithAMissingRunSaidSo) {
  const test::ScratchDir dir("summary_test");
  const std::vector<PlannedRun> runs = {Planned("asaa", 1), Planned("asaa", 2), Planned("yaw_velocity", 1)};
  WriteRun(dir.path(), runs[0], 2, 3.5);
  WriteRun(dir.path(), runs[2], 0, 4.5);
  const std::vector<SummaryRow> written = WriteSummary(dir.path(), runs);
  const std::vector<SummaryRow> read = ReadSummary(dir / "summary.csv");
  ASSERT_EQ(read.size(), 3u);
  ASSERT_EQ(written.size(), 3u);
  for (std::size_t i = 0; i < 3; ++i) {
    EXPECT_EQ(read[i].run_id, runs[i].id);
    EXPECT_EQ(read[i].paradigm, runs[i].paradigm);
    EXPECT_EQ(read[i].seed, runs[i].seed);
    EXPECT_EQ(read[i].Failed(), written[i].Failed());
  }
  EXPECT_EQ(read[0].Number("collisions"), 2.0);
  EXPECT_EQ(read[0].Number("mean_speed_mps"), 1.25);
  EXPECT_TRUE(read[1].Missing());
  EXPECT_TRUE(read[1].Failed());
  EXPECT_THAT(read[1].values.at("failure_reason"), HasSubstr("no result"));
  EXPECT_FALSE(read[2].Failed());
}

TEST(Summary, WallClockStaysOutOfTheSummary) {
  const test::ScratchDir dir("summary_test_wall");
  const std::vector<PlannedRun> runs = {Planned("asaa", 1), Planned("asaa", 2)};
  WriteRun(dir.path(), runs[0], 1, 3.5);
  (void)WriteSummary(dir.path(), runs);
  const std::string summary = sim::ReadTextFile(dir / "summary.csv");
  EXPECT_EQ(summary.find("wall_time_s"), std::string::npos);
  EXPECT_EQ(summary.find("real_time_factor"), std::string::npos);
  EXPECT_EQ(summary.substr(0, summary.find('\n')).rfind("run_id,variant,", 0), 0u);
  // wall_clock.csv: the runs with a result only
  EXPECT_EQ(sim::ReadTextFile(dir / "wall_clock.csv"),
            "run_id,wall_time_s,real_time_factor,process_wall_s,peak_rss_mb\n" + runs[0].id + ",3.5,0,,\n");
}

TEST(Summary, ColumnsAreTheMetricsLessTheWallClock) {
  const std::vector<std::string> c = SummaryColumns();
  ASSERT_GE(c.size(), 3u);
  EXPECT_EQ(c[0], "run_id");
  EXPECT_EQ(c[1], "variant");
  EXPECT_EQ(c.size(), sim::MetricColumns().size());  // + run_id, variant; - wall_time_s, real_time_factor
}

TEST(Summary, RunIdsSplitIntoTheirParts) {
  std::string scenario, paradigm, variant;
  int seed = 0;
  ASSERT_TRUE(ParseRunId("arena__yaw_planned__fov=60__s17", &scenario, &paradigm, &variant, &seed));
  EXPECT_EQ(scenario, "arena");
  EXPECT_EQ(paradigm, "yaw_planned");
  EXPECT_EQ(variant, "fov=60");
  EXPECT_EQ(seed, 17);
  EXPECT_FALSE(ParseRunId("arena__asaa__s1", &scenario, &paradigm, &variant, &seed));
  EXPECT_FALSE(ParseRunId("arena__asaa__base__x1", &scenario, &paradigm, &variant, &seed));
}

TEST(Summary, ReadRefusesAFileThatIsNotASummary) {
  const test::ScratchDir dir("summary_test_bad");
  sim::WriteFileAtomic(dir / "summary.csv", "a,b\n1,2\n");
  EXPECT_THROW((void)ReadSummary(dir / "summary.csv"), std::runtime_error);
  sim::WriteFileAtomic(dir / "short.csv", "run_id,variant,status\nx,base\n");
  try {
    (void)ReadSummary(dir / "short.csv");
    FAIL() << "expected an error";
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("short.csv:2: expected 3 fields, got 2"));
  }
}

TEST(Summary, TableHasAGroupPerScenarioAndParadigm) {
  const test::ScratchDir dir("summary_test_table");
  const std::vector<PlannedRun> runs = {Planned("asaa", 1), Planned("asaa", 2), Planned("yaw_velocity", 1)};
  WriteRun(dir.path(), runs[0], 2, 1.0);
  WriteRun(dir.path(), runs[1], 4, 1.0);
  std::ostringstream os;
  PrintSweepTable(WriteSummary(dir.path(), runs), os);
  EXPECT_THAT(os.str(), HasSubstr("street     asaa                   2      0       3.00"));
  EXPECT_THAT(os.str(), HasSubstr("street     yaw_velocity           1      1          -"));
}

}  // namespace
}  // namespace asaa::tools
