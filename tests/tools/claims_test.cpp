// tools/claims.cpp: the verdict rule of results/README.md on exact
// intervals, and the claims judged from summary rows.

#include "tools/claims.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/report_html.hpp"

namespace asaa::tools {
namespace {

using ::testing::HasSubstr;

Interval Change(double lo, double hi, int n = 10) {
  Interval iv;
  iv.estimate = 0.5 * (lo + hi);
  iv.lo = lo;
  iv.hi = hi;
  iv.n = n;
  iv.defined = true;
  return iv;
}

std::string Verdict(const Interval& iv, double paper, int direction) {
  std::string why;
  const std::string v = ChangeVerdict(iv, paper, direction, &why);
  EXPECT_FALSE(why.empty());
  return v;
}

TEST(Claims, VerdictRule) {
  // a reduction of 83%
  EXPECT_EQ(Verdict(Change(-0.95, -0.40), -0.83, -1), "reproduced");
  EXPECT_EQ(Verdict(Change(-0.60, -0.20), -0.83, -1), "not reproduced");  // same direction, short of it
  EXPECT_EQ(Verdict(Change(-0.30, 0.20), -0.83, -1), "not reproduced");   // holds 0, excludes -83%
  EXPECT_EQ(Verdict(Change(-0.90, 0.20), -0.83, -1), "not enough runs to tell");  // holds both
  EXPECT_EQ(Verdict(Change(0.10, 0.50), -0.83, -1), "opposite");
  EXPECT_EQ(Verdict(Change(-0.95, -0.90, 2), -0.83, -1), "not enough runs to tell");  // 2 pairs
  Interval zero_ref;
  zero_ref.n = 5;
  EXPECT_EQ(Verdict(zero_ref, -0.83, -1), "not enough runs to tell");
  // over 25% faster
  EXPECT_EQ(Verdict(Change(0.10, 0.40), 0.25, +1), "reproduced");
  EXPECT_EQ(Verdict(Change(0.05, 0.20), 0.25, +1), "not reproduced");
  EXPECT_EQ(Verdict(Change(-0.40, -0.10), 0.25, +1), "opposite");
  // slightly lower: a direction only
  EXPECT_EQ(Verdict(Change(-0.10, -0.02), std::nan(""), -1), "reproduced");
  EXPECT_EQ(Verdict(Change(-0.10, 0.05), std::nan(""), -1), "not enough runs to tell");
  EXPECT_EQ(Verdict(Change(0.02, 0.10), std::nan(""), -1), "opposite");
}

SummaryRow Row(const std::string& type, const std::string& paradigm, int seed, double moving, double crashes,
               double speed, bool failed = false) {
  SummaryRow r;
  r.run_id = type + "__" + paradigm + "__base__s" + std::to_string(seed);
  r.scenario = type;
  r.variant = "base";
  r.paradigm = paradigm;
  r.seed = seed;
  r.values = {{"scenario", type},
              {"status", failed ? "failed" : "ok"},
              {"collisions_moving", std::to_string(moving)},
              {"crashes", std::to_string(crashes)},
              {"mean_speed_mps", std::to_string(speed)}};
  return r;
}

TEST(Claims, FromRows) {
  std::vector<SummaryRow> rows;
  for (int s = 1; s <= 4; ++s) {
    rows.push_back(Row("street", "asaa", s, 1, 0, 0.9));
    rows.push_back(Row("street", "rotating_velocity", s, 2, 0, 0.9));
    rows.push_back(Row("street", "yaw_planned", s, 3, 1, 1.0));
    rows.push_back(Row("street", "yaw_velocity", s, 10, 1, 1.0));
  }
  rows.push_back(Row("street", "asaa", 5, 50, 9, 0.1, true));  // failed: left out
  const std::vector<ClaimResult> res = EvaluateClaims(rows, BootstrapOptions{});
  ASSERT_EQ(res.size(), PaperClaims().size());
  auto find = [&](const std::string& id) {
    for (const ClaimResult& r : res) {
      if (r.claim->id == id) return r;
    }
    return ClaimResult{};
  };
  // street asaa -90% on every seed: at or beyond -83%
  EXPECT_EQ(find("street_asaa_moving").verdict, "reproduced");
  EXPECT_THAT(find("street_asaa_moving").ours, HasSubstr("-90% [-90%, -90%], 4 paired seeds"));
  // no arena runs
  EXPECT_EQ(find("arena_asaa_moving").verdict, "not enough runs to tell");
  // crashes: none with a rotatable camera; the arena has no runs for "several"
  EXPECT_EQ(find("rotatable_no_crash").verdict, "not enough runs to tell");
  EXPECT_EQ(find("fixed_several_crashes").verdict, "not enough runs to tell");
  // street speed -10% with every pair: slightly lower
  EXPECT_EQ(find("street_rotatable_speed").verdict, "reproduced");
}

TEST(ReportHtml, Base64AndEscape) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(HtmlEscape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

}  // namespace
}  // namespace asaa::tools
