#include "core/units.hpp"
#include "core/gaze/sud.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

constexpr double kFov = DegToRad(80.0);

TEST(Sud, DirectionsCoverTheCircle) {
  Sud sud(SudParams{});
  ASSERT_EQ(sud.Size(), 16);
  for (int i = 0; i < sud.Size(); ++i) {
    EXPECT_NEAR(sud.Direction(i), i * kPi / 8.0, 1e-15);
    EXPECT_EQ(sud.Index(sud.Direction(i)), i);
    EXPECT_EQ(sud.Index(sud.Direction(i) - 2.0 * kPi), i);
    EXPECT_EQ(sud.Values()[static_cast<std::size_t>(i)], 0.0);
  }
  // nearest direction
  EXPECT_EQ(sud.Index(0.1), 0);
  EXPECT_EQ(sud.Index(0.3), 1);
  EXPECT_EQ(sud.Index(-0.1), 0);
  EXPECT_EQ(sud.Index(-0.3), 15);
  EXPECT_EQ(sud.Index(kPi), 8);
}

// eq:L by hand: -eps1 dp.d_i / L_h - eps2 |dp_z| + l(d_i)
TEST(Sud, IncrementsMatchHandComputation) {
  SudParams p;
  Sud sud(p);
  // case 1: hovering, camera at 0: d_0 in view, d_8 (pi) out of view
  EXPECT_NEAR(sud.Increment(0, Eigen::Vector3d::Zero(), 0.0, kFov), 0.4, 1e-12);
  EXPECT_NEAR(sud.Increment(8, Eigen::Vector3d::Zero(), 0.0, kFov), -0.05, 1e-12);
  // case 2: moving 0.05 m along +x, camera at 0
  const Eigen::Vector3d dx(0.05, 0.0, 0.0);
  EXPECT_NEAR(sud.Increment(0, dx, 0.0, kFov), -1.0 * 0.05 / 10.0 + 0.4, 1e-12);
  EXPECT_NEAR(sud.Increment(8, dx, 0.0, kFov), +1.0 * 0.05 / 10.0 - 0.05, 1e-12);
  EXPECT_NEAR(sud.Increment(4, dx, 0.0, kFov), -0.05, 1e-12);  // perpendicular: cos = 0
  // case 3: dp = (0.03, -0.04, 0.02), camera at 3 pi / 4: d_6 in view, d_2 out
  const Eigen::Vector3d dp(0.03, -0.04, 0.02);
  const double c6 = std::cos(6 * kPi / 8), s6 = std::sin(6 * kPi / 8);
  EXPECT_NEAR(sud.Increment(6, dp, 0.75 * kPi, kFov),
              -(0.03 * c6 - 0.04 * s6) / 10.0 - 1.2 * 0.02 + 0.4, 1e-12);
  const double c2 = std::cos(2 * kPi / 8), s2 = std::sin(2 * kPi / 8);
  EXPECT_NEAR(sud.Increment(2, dp, 0.75 * kPi, kFov),
              -(0.03 * c2 - 0.04 * s2) / 10.0 - 1.2 * 0.02 - 0.05, 1e-12);
  // update applies them with clamping (eq:update)
  sud.Update(dp, 0.75 * kPi, kFov);
  EXPECT_NEAR(sud.U(6 * kPi / 8), -(0.03 * c6 - 0.04 * s6) / 10.0 - 1.2 * 0.02 + 0.4, 1e-12);
  EXPECT_EQ(sud.U(2 * kPi / 8), 0.0);  // clamped at l_min
}

SudParams HalfFov() {
  SudParams p;
  p.hit_rule = SudHitRule::kHalfFov;
  return p;
}

TEST(Sud, HalfFovHitRegionAroundTheCamera) {
  Sud sud(HalfFov());
  sud.Update(Eigen::Vector3d::Zero(), 0.0, kFov);
  // 80 deg: d = -22.5, 0, 22.5 deg are within 40 deg; 45 deg is not
  for (int i = 0; i < sud.Size(); ++i) {
    const bool in = i == 0 || i == 1 || i == 15;
    EXPECT_DOUBLE_EQ(sud.Values()[static_cast<std::size_t>(i)], in ? 0.4 : 0.0) << i;
  }
  // the hit test wraps around pi
  Sud s2(HalfFov());
  s2.Update(Eigen::Vector3d::Zero(), -kPi + 0.1, kFov);
  EXPECT_DOUBLE_EQ(s2.U(kPi), 0.4);
  EXPECT_DOUBLE_EQ(s2.U(kPi - kPi / 8), 0.4);
  EXPECT_DOUBLE_EQ(s2.U(-kPi + kPi / 8), 0.4);
}

TEST(Sud, NearestHitRuleCreditsOnlyTheAxisDirection) {
  Sud sud(SudParams{});  // default "nearest"
  sud.Update(Eigen::Vector3d::Zero(), 0.3, kFov);  // nearest direction: pi/8
  for (int i = 0; i < sud.Size(); ++i)
    EXPECT_DOUBLE_EQ(sud.Values()[static_cast<std::size_t>(i)], i == 1 ? 0.4 : 0.0) << i;
  Sud s2(SudParams{});
  s2.Update(Eigen::Vector3d::Zero(), -kPi + 0.1, kFov);
  EXPECT_DOUBLE_EQ(s2.U(kPi), 0.4);
  EXPECT_DOUBLE_EQ(s2.U(kPi - kPi / 8), 0.0);
  // the hand-computed increment of eq:L for both rules at the axis direction
  const Eigen::Vector3d dp(0.02, 0.01, -0.01);
  const double want = -(0.02 * std::cos(kPi / 8) + 0.01 * std::sin(kPi / 8)) / 10.0 - 1.2 * 0.01 + 0.4;
  EXPECT_NEAR(Sud(SudParams{}).Increment(1, dp, 0.3, kFov), want, 1e-12);
  EXPECT_NEAR(Sud(HalfFov()).Increment(1, dp, 0.3, kFov), want, 1e-12);
  // a neighbour inside the FOV: a miss for "nearest", a hit for "half_fov"
  EXPECT_NEAR(Sud(SudParams{}).Increment(0, dp, 0.3, kFov), -0.02 / 10.0 - 1.2 * 0.01 - 0.05, 1e-12);
  EXPECT_NEAR(Sud(HalfFov()).Increment(0, dp, 0.3, kFov), -0.02 / 10.0 - 1.2 * 0.01 + 0.4, 1e-12);
}

TEST(Sud, SaturatesAndDecays) {
  Sud sud(SudParams{});
  for (int k = 0; k < 3; ++k) sud.Update(Eigen::Vector3d::Zero(), 0.0, kFov);
  EXPECT_DOUBLE_EQ(sud.U(0.0), 1.0);
  for (int k = 0; k < 10; ++k) sud.Update(Eigen::Vector3d::Zero(), kPi, kFov);
  EXPECT_NEAR(sud.U(0.0), 0.5, 1e-12);
  for (int k = 0; k < 20; ++k) sud.Update(Eigen::Vector3d::Zero(), kPi, kFov);
  EXPECT_DOUBLE_EQ(sud.U(0.0), 0.0);
}

TEST(Sud, BoundsHoldOverRandomUpdates) {
  for (const SudParams& p : {SudParams{}, HalfFov()}) {
  Sud sud(p);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> dp(-0.5, 0.5), yaw(-10.0, 10.0), fov(0.1, 3.0);
  for (int k = 0; k < 10000; ++k) {
    sud.Update(Eigen::Vector3d(dp(rng), dp(rng), 0.2 * dp(rng)), yaw(rng), fov(rng));
    for (double v : sud.Values()) {
      ASSERT_GE(v, p.l_min);
      ASSERT_LE(v, p.l_max);
      ASSERT_TRUE(std::isfinite(v));
    }
  }
  }
}

// the authors' updateHeadBuffer: the nearest piece and (m - 1) / 2 a side,
// m = floor(theta_h / delta) made odd
TEST(Sud, AuthorsHitRuleCountsNeighboursFromTheFov) {
  SudParams p;
  p.hit_rule = SudHitRule::kAuthors;
  const double d = kPi / 8;
  auto hits = [&](double fov_deg) {
    Sud s(p);
    std::vector<int> out;
    for (int i = 0; i < s.Size(); ++i)
      if (s.IsHit(i, 2.0 * d + 0.01, DegToRad(fov_deg))) out.push_back(i);
    return out;
  };
  EXPECT_EQ(hits(62.0), (std::vector<int>{2}));            // m = 2 -> 1: the nearest only
  EXPECT_EQ(hits(80.0), (std::vector<int>{1, 2, 3}));      // m = 3: one a side
  EXPECT_EQ(hits(120.0), (std::vector<int>{0, 1, 2, 3, 4}));  // m = 5: two a side
  EXPECT_EQ(hits(10.0), (std::vector<int>{2}));            // narrower than a piece: the nearest
  // around the ring: the axis at direction 0 credits 15 and 1
  Sud s(p);
  EXPECT_TRUE(s.IsHit(15, 0.0, DegToRad(80.0)));
  EXPECT_TRUE(s.IsHit(1, 0.0, DegToRad(80.0)));
  EXPECT_FALSE(s.IsHit(2, 0.0, DegToRad(80.0)));
}

TEST(Sud, AuthorsMissIsScaledBySpeedWithoutDisplacementTerms) {
  SudParams p;
  p.miss_form = SudMissForm::kAuthors;
  p.l_min = -10.0;  // no clamping below
  Sud s(p);
  for (int i = 0; i < s.Size(); ++i) s.Update(Eigen::Vector3d::Zero(), i * kPi / 8, 0.1);  // all hit once
  const std::vector<double> before = s.Values();
  // 2 m/s on y: miss 0.05 x 2 = 0.1, the displacement (1 m, 0.5 m up) ignored
  s.Update(Eigen::Vector3d(1.0, 0.0, 0.5), 0.0, 0.1, Eigen::Vector2d(1.0, -2.0));
  EXPECT_NEAR(s.Values()[0], std::min(before[0] + 0.4, 1.0), 1e-12);
  for (int i = 1; i < s.Size(); ++i) EXPECT_NEAR(s.Values()[static_cast<std::size_t>(i)], before[static_cast<std::size_t>(i)] - 0.1, 1e-12) << i;
  // slow: at least 0.03
  EXPECT_NEAR(s.Increment(5, Eigen::Vector3d(3.0, 0.0, 1.0), 0.0, 0.1, Eigen::Vector2d(0.2, 0.1)), -0.03, 1e-12);
  // the cost form stands in for both null keys; a key overrides it
  SudParams q;
  EXPECT_EQ(EffectiveHitRule(q, GazeForm::kPaper), SudHitRule::kNearest);
  EXPECT_EQ(EffectiveHitRule(q, GazeForm::kAuthors), SudHitRule::kAuthors);
  EXPECT_EQ(EffectiveMissForm(q, GazeForm::kAuthors), SudMissForm::kAuthors);
  q.hit_rule = SudHitRule::kHalfFov;
  q.miss_form = SudMissForm::kPaper;
  EXPECT_EQ(EffectiveHitRule(q, GazeForm::kAuthors), SudHitRule::kHalfFov);
  EXPECT_EQ(EffectiveMissForm(q, GazeForm::kAuthors), SudMissForm::kPaper);
}

TEST(Sud, RejectsBadParameters) {
  SudParams p;
  p.resolution_rad = 0.0;
  EXPECT_THROW(Sud{p}, std::invalid_argument);
  p = SudParams{};
  p.l_min = 2.0;
  EXPECT_THROW(Sud{p}, std::invalid_argument);
}

}  // namespace
}  // namespace asaa::core
