// tools/report/claims.cpp: the verdict rule of results/README.md on exact
// intervals, and the claims judged from summary rows.

#include "tools/report/claims.hpp"

#include <cmath>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/report/report_html.hpp"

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

std::string Verdict(const Interval& iv, double paper, int direction, double p = 0.001) {
  std::string why;
  const std::string v = ChangeVerdict(iv, p, paper, direction, &why);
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
  EXPECT_EQ(Verdict(Change(-0.95, -0.90, 9), -0.83, -1), "not enough runs to tell");  // 9 pairs
  EXPECT_EQ(Verdict(Change(-0.95, -0.90, 10), -0.83, -1), "reproduced");              // 10 pairs
  // an interval that excludes 0 while the sign-flip test does not reject
  EXPECT_EQ(Verdict(Change(-0.95, -0.40), -0.83, -1, 0.06), "not enough runs to tell");
  EXPECT_EQ(Verdict(Change(0.10, 0.50), -0.83, -1, 0.06), "not reproduced");  // excludes -83% whatever p
  // short of the paper's figure needs no test: the interval excludes it
  EXPECT_EQ(Verdict(Change(-0.60, -0.20), -0.83, -1, 0.5), "not reproduced");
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
  for (int s = 1; s <= 12; ++s) {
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
  EXPECT_THAT(find("street_asaa_moving").ours,
              HasSubstr("-90% [-90%, -90%], 12 paired seeds, sign-flip p = 0.000"));
  EXPECT_NEAR(find("street_asaa_moving").test.p, 2.0 / 4096.0, 1e-15);  // all 12 signs alike: 2 of 2^12
  // no arena runs
  EXPECT_EQ(find("arena_asaa_moving").verdict, "not enough runs to tell");
  // crashes: none with a rotatable camera; the arena has no runs for "several"
  EXPECT_EQ(find("rotatable_no_crash").verdict, "not enough runs to tell");
  EXPECT_EQ(find("fixed_several_crashes").verdict, "not enough runs to tell");
  // street speed -10% with every pair: slightly lower
  EXPECT_EQ(find("street_rotatable_speed").verdict, "reproduced");
}

// the quick sweep's case: 3 paired seeds, however alike, give no verdict, not
// even "no crash" with a crash among them
TEST(Claims, ThreePairedSeedsAreNotEnough) {
  std::vector<SummaryRow> rows;
  for (int s = 1; s <= 3; ++s) {
    rows.push_back(Row("street", "asaa", s, 9, 1, 0.9));
    rows.push_back(Row("street", "yaw_velocity", s, 1, 0, 1.0));
  }
  for (const ClaimResult& r : EvaluateClaims(rows, BootstrapOptions{})) {
    EXPECT_EQ(r.verdict, "not enough runs to tell") << r.claim->id;
  }
}

// claims judged per variant: a variant's own rows only
TEST(Claims, PerVariant) {
  std::vector<SummaryRow> rows;
  for (int s = 1; s <= 12; ++s) {
    rows.push_back(Row("street", "asaa", s, 1, 0, 0.9));
    rows.push_back(Row("street", "yaw_velocity", s, 10, 0, 1.0));
    SummaryRow a = Row("street", "asaa", s, 20, 0, 0.9);
    a.variant = "authors";
    SummaryRow v = Row("street", "yaw_velocity", s, 10, 0, 1.0);
    v.variant = "authors";
    rows.push_back(a);
    rows.push_back(v);
  }
  EXPECT_EQ(ClaimVariants(rows), (std::vector<std::string>{"base", "authors"}));
  auto verdict = [&](const std::string& variant) {
    for (const ClaimResult& r : EvaluateClaims(rows, BootstrapOptions{}, variant))
      if (r.claim->id == "street_asaa_moving") return r.verdict;
    return std::string();
  };
  EXPECT_EQ(verdict("base"), "reproduced");
  EXPECT_EQ(verdict("authors"), "opposite");
}

TEST(ReportHtml, Base64AndEscape) {
  EXPECT_EQ(Base64(""), "");
  EXPECT_EQ(Base64("f"), "Zg==");
  EXPECT_EQ(Base64("fo"), "Zm8=");
  EXPECT_EQ(Base64("foo"), "Zm9v");
  EXPECT_EQ(Base64("foobar"), "Zm9vYmFy");
  EXPECT_EQ(HtmlEscape("<a href=\"x\">&'</a>"), "&lt;a href=&quot;x&quot;&gt;&amp;&#39;&lt;/a&gt;");
}

TEST(ReportHtml, SectionsAblationAndDeterminism) {
  HtmlReportInputs in;
  for (int s = 1; s <= 3; ++s) {
    in.rows.push_back(Row("street", "asaa", s, 1, 0, 0.9));
    in.rows.push_back(Row("street", "yaw_velocity", s, 3, 1, 1.0));
  }
  in.collisions["street__asaa__base__s1"] = {{"t_s", "object", "cause", "robot_speed_mps", "hovering", "crash"},
                                             {"1.500", "pedestrian 4", "hover", "0.100", "1", "0"}};
  in.clips["street__asaa__base__s1"][1] = "runs/street__asaa__base__s1/clips/collision_1_t1.5.mp4";
  in.generated = "2026-01-01T00:00:00Z";
  ReportOptions o;
  const std::string page = ReportHtml(in, o);
  for (const char* id : {"experiment", "headline", "claims", "figures", "collisions", "runs"}) {
    EXPECT_THAT(page, HasSubstr("<section id=\"" + std::string(id) + "\">"));
  }
  EXPECT_THAT(page, ::testing::Not(HasSubstr("<section id=\"ablation\">")));  // one variant
  EXPECT_THAT(page, HasSubstr("href=\"runs/street__asaa__base__s1/clips/collision_1_t1.5.mp4\""));
  EXPECT_THAT(page, HasSubstr("<td>pedestrian 4</td><td>hover</td>"));
  EXPECT_EQ(page, ReportHtml(in, o));  // deterministic
  // a second variant: the ablation table
  for (int s = 1; s <= 3; ++s) {
    SummaryRow r = Row("street", "asaa", s, 2, 0, 0.8);
    r.variant = "no_sync";
    r.run_id = "street__asaa__no_sync__s" + std::to_string(s);
    in.rows.push_back(r);
  }
  const std::string with = ReportHtml(in, o);
  EXPECT_THAT(with, HasSubstr("<section id=\"ablation\">"));
  EXPECT_THAT(with, HasSubstr("+100% [+100%, +100%]"));  // no_sync doubles asaa's moving collisions
}

}  // namespace
}  // namespace asaa::tools
