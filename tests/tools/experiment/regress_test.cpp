// tools/regress: tolerances and verdicts against a baseline, and the baseline file read back.

#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>

#include "tests/testing/scratch_dir.hpp"
#include "tools/experiment/regress.hpp"

namespace asaa::tools {
namespace {

using ::testing::HasSubstr;

TEST(Regress, ToleranceAndVerdicts) {
  std::map<std::string, RegressSums> base, now;
  base["street/asaa"] = RegressSums{2, 0, 4, 2, 0};
  now["street/asaa"] = RegressSums{2, 0, 6, 5, 0};
  RegressTolerance tol;  // abs 2, rel 0.5
  std::vector<RegressLine> lines = CompareToBaseline(now, base, tol);
  auto find = [&](const std::string& m) {
    for (const RegressLine& l : lines) {
      if (l.metric == m) return l;
    }
    return RegressLine{};
  };
  EXPECT_FALSE(find("collisions").regression);  // 6 <= 4 + max(2, 2)
  EXPECT_EQ(find("collisions").allowed, 6.0);
  EXPECT_TRUE(find("collisions_moving").regression);  // 5 > 2 + 2
  EXPECT_EQ(find("collisions_moving").verdict, "REGRESSION");
  now["street/asaa"].failed = 1;
  lines = CompareToBaseline(now, base, tol);
  EXPECT_TRUE(find("failed").regression);
  now.erase("street/asaa");
  now["street/yaw_velocity"] = RegressSums{2, 0, 0, 0, 0};
  lines = CompareToBaseline(now, base, tol);
  ASSERT_EQ(lines.size(), 2u);
  EXPECT_TRUE(lines[0].regression);
  EXPECT_TRUE(lines[1].regression);
}

TEST(Regress, BaselineRoundTrips) {
  std::map<std::string, RegressSums> sums;
  sums["street/asaa"] = RegressSums{3, 0, 5, 2, 1};
  sums["arena/no_sync/yaw_velocity"] = RegressSums{1, 1, 0, 0, 0};
  const test::ScratchDir dir("regress_test");
  const std::string path = dir / "baseline.json";
  std::ofstream(path) << BaselineJson("x", sums);
  const auto back = ReadBaseline(path);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back.at("street/asaa").collisions, 5.0);
  EXPECT_EQ(back.at("street/asaa").crashes, 1.0);
  EXPECT_EQ(back.at("arena/no_sync/yaw_velocity").failed, 1);
  const std::string bad = dir / "bad_baseline.json";
  std::ofstream(bad) << "{\"street/asaa/colisions\": 3}\n";
  try {
    ReadBaseline(bad);
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_THAT(e.what(), HasSubstr("unknown key \"street/asaa/colisions\""));
  }
}

}  // namespace
}  // namespace asaa::tools
