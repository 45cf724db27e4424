// tools/report: the Markdown report on synthetic summary rows (paired changes, failures, determinism).

#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/report/report.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {
namespace {

using ::testing::HasSubstr;

SummaryRow Row(const std::string& id, const std::string& status, double collisions, double moving,
               double crashes, double speed) {
  SummaryRow r;
  r.run_id = id;
  std::string v;
  EXPECT_TRUE(ParseRunId(id, &r.scenario, &r.paradigm, &v, &r.seed));
  r.variant = v;
  r.values = {{"status", status},
              {"collisions", std::to_string(collisions)},
              {"collisions_moving", std::to_string(moving)},
              {"crashes", std::to_string(crashes)},
              {"mean_speed_mps", std::to_string(speed)},
              {"failure_reason", status == "failed" ? "exit status 3" : ""}};
  return r;
}

TEST(Report, PairedChangeAgainstYawVelocity) {
  std::vector<SummaryRow> rows;
  for (int s = 1; s <= 4; ++s) {
    rows.push_back(Row("street__asaa__base__s" + std::to_string(s), "ok", 1, 1, 0, 1.5));
    rows.push_back(Row("street__yaw_velocity__base__s" + std::to_string(s), "ok", 4, 2, 1, 1.0));
  }
  rows.push_back(Row("street__asaa__base__s5", "failed", 0, 0, 0, 0));
  ReportOptions o;
  const std::string md = ReportMarkdown(rows, o);
  EXPECT_THAT(md, HasSubstr("## street"));
  EXPECT_THAT(md, HasSubstr("| asaa | 5 | 1 | 1.00 [1.00, 1.00] (4) | 1.00 [1.00, 1.00] (4) |"));
  // collisions -75%, moving -50%, crashes -100%, speed +50%, exact since each pair has the same ratio
  EXPECT_THAT(md, HasSubstr("| asaa | 4 | -75% [-75%, -75%] | -50% [-50%, -50%] | -100% [-100%, -100%] | "
                            "+50% [+50%, +50%] |"));
  EXPECT_THAT(md, HasSubstr("`street__asaa__base__s5`: exit status 3"));
  EXPECT_EQ(md, ReportMarkdown(rows, o));  // deterministic
}

}  // namespace
}  // namespace asaa::tools
