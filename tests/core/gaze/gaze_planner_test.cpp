#include "core/units.hpp"
#include "core/gaze/gaze_planner.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asaa::core {
namespace {

constexpr double kFov = DegToRad(80.0);
constexpr double kRate = 1.2;        // gaze rate limit (rad/s)
constexpr double kDt = 1.0 / 30.0;   // planning and SUD period (s)

// ---- unit properties of the cost terms

// the one-turn shortcut in WrapPi gives exactly what std::remainder gives
TEST(WrapPi, EqualsTheRemainderReferenceBitForBit) {
  auto reference = [](double a) {
    if (a > -kPi && a <= kPi) return a;
    double w = std::remainder(a, 2.0 * kPi);
    if (w <= -kPi) w += 2.0 * kPi;
    return w;
  };
  std::vector<double> a;
  for (double m : {1.0, 2.0, 3.0, 4.0, 5.0}) {
    for (double s : {-1.0, 1.0}) {
      double x = s * m * kPi;
      for (int k = 0; k < 40; ++k) x = std::nextafter(x, -s * 1e9);  // walk below
      for (int k = 0; k < 80; ++k) {
        a.push_back(x);
        x = std::nextafter(x, s * 1e9);
      }
    }
  }
  for (int i = -400000; i <= 400000; ++i) a.push_back(i * 3.3e-5 * 1.0000001);  // [-13.2, 13.2]
  for (double x : {0.0, -0.0, 2.0 * kPi, -2.0 * kPi, 1e3, -1e3, 1e300, -1e300}) a.push_back(x);
  for (const double x : a) {
    const double got = WrapPi(x), want = reference(x);
    ASSERT_EQ(std::memcmp(&got, &want, sizeof got), 0) << "a = " << x << ": " << got << " vs " << want;
  }
  EXPECT_TRUE(std::isnan(WrapPi(std::nan(""))));
  EXPECT_TRUE(std::isnan(WrapPi(INFINITY)));
}

TEST(GazePenalty, ZeroInsideQuadraticOutside) {
  EXPECT_EQ(GazePenalty(0.0, kFov), 0.0);
  EXPECT_EQ(GazePenalty(0.5 * kFov, kFov), 0.0);
  EXPECT_EQ(GazePenalty(-0.5 * kFov, kFov), 0.0);
  EXPECT_NEAR(GazePenalty(2.0, kFov), 4.0 - 0.25 * kFov * kFov, 1e-15);
  EXPECT_NEAR(GazePenalty(-2.0, kFov), 4.0 - 0.25 * kFov * kFov, 1e-15);
}

TEST(GazeCandidates, DomainsOfThePaper) {
  GazeParams p;
  const std::vector<double> lim = GazeCandidates(p, GazeCoordinate::kHinge, 0.7);
  ASSERT_EQ(lim.size(), 19u);  // -pi-delta .. pi+delta
  EXPECT_NEAR(lim.front(), -kPi - kPi / 8, 1e-12);
  EXPECT_NEAR(lim.back(), kPi + kPi / 8, 1e-12);
  const std::vector<double> fr = GazeCandidates(p, GazeCoordinate::kWorldYaw, 0.7);
  ASSERT_EQ(fr.size(), 16u);  // xi0-pi .. xi0+pi-delta
  EXPECT_NEAR(fr.front(), 0.7 - kPi, 1e-12);
  EXPECT_NEAR(fr.back(), 0.7 + kPi - kPi / 8, 1e-12);
}

TEST(GazeCosts, TermsMatchTheEquations) {
  GazeParams p;
  Sud sud(SudParams{});
  sud.Update(Eigen::Vector3d::Zero(), 0.0, kFov);  // U = 0.4 around yaw 0
  GazeInput in;
  in.sud = &sud;
  in.hfov_rad = kFov;
  in.reference_yaw_rad = 0.5;
  in.current_rad = 0.1;
  in.last_planned_rad = 0.2;
  in.has_goal = true;
  in.goal_dir_W = 2.0;
  in.v_W = Eigen::Vector2d(0.0, -1.0);
  in.obstacles.push_back({Eigen::Vector2d(-2.0, 0.0), Eigen::Vector2d(0.6, 0.8)});
  const double xi = -0.5;  // hinge: world yaw 0
  const GazeCostTerms f = GazeCosts(p, in, xi);
  const double g = 0.25 * kFov * kFov;
  EXPECT_NEAR(f.f1, (4.0 - g) * (1.0 - 0.0), 1e-12);                  // eq:f1, U(2.0) = 0
  EXPECT_NEAR(f.f2, 1.0 * (0.25 * kPi * kPi - g) * 1.0, 1e-12);        // eq:f2, d_v = -pi/2
  EXPECT_NEAR(f.f3, 1.0 * 1.0 / 2.0 * (kPi * kPi - g), 1e-12);         // eq:f3, d_o = pi
  EXPECT_NEAR(f.f4, 0.4, 1e-12);                                       // eq:f4
  EXPECT_NEAR(f.f5, 0.49, 1e-12);                                      // eq:f5
  // the planner's cost is the weighted sum (eq:Fx) at its chosen angle
  auto planner = MakeGazePlanner("multi_objective", p);
  const GazeResult r = planner->Plan(in);
  const GazeCostTerms fr = GazeCosts(p, in, r.angle_rad);
  EXPECT_NEAR(r.cost, p.lambda1 * fr.f1 + p.lambda2 * fr.f2 + p.lambda3 * fr.f3 + p.lambda4 * fr.f4 +
                          p.lambda5 * fr.f5, 1e-12);
  for (double c : GazeCandidates(p, in.coordinate, in.current_rad)) {
    const GazeCostTerms fc = GazeCosts(p, in, c);
    EXPECT_LE(r.cost, p.lambda1 * fc.f1 + p.lambda2 * fc.f2 + p.lambda3 * fc.f3 +
                          p.lambda4 * fc.f4 + p.lambda5 * fc.f5 + 1e-12);
  }
  EXPECT_NEAR(r.yaw_W, WrapPi(0.5 + r.angle_rad), 1e-12);
}

// ---- the authors' forms (local_planning_dynamic.cpp), each against hand-computed values

// an input in the free domain (candidate = world yaw) with an empty SUD (U = 0)
GazeInput FreeInput(const Sud& sud) {
  GazeInput in;
  in.coordinate = GazeCoordinate::kWorldYaw;
  in.sud = &sud;
  in.hfov_rad = kFov;
  in.current_rad = 0.0;
  in.last_planned_rad = 0.0;
  return in;
}

TEST(GazeForms, CostFormSetsTheThreeTermsAndEachKeyOverridesIt) {
  GazeParams p;
  GazeForms f = EffectiveGazeForms(p);
  EXPECT_FALSE(f.f1_chosen_primitive || f.f2_authors || f.f3_authors);
  p.cost_form = GazeForm::kAuthors;
  f = EffectiveGazeForms(p);
  EXPECT_TRUE(f.f1_chosen_primitive && f.f2_authors && f.f3_authors);
  p.f2_form = GazeForm::kPaper;
  f = EffectiveGazeForms(p);
  EXPECT_TRUE(f.f1_chosen_primitive && !f.f2_authors && f.f3_authors);
  p = GazeParams{};
  p.f3_form = GazeForm::kAuthors;
  f = EffectiveGazeForms(p);
  EXPECT_TRUE(!f.f1_chosen_primitive && !f.f2_authors && f.f3_authors);
}

TEST(GazeForms, AuthorsF1TargetsTheChosenPrimitiveWithAPlainSquaredAngle) {
  GazeParams p;
  p.f1_target = F1Target::kChosenPrimitive;
  Sud sud(SudParams{});
  GazeInput in = FreeInput(sud);
  in.has_goal = true;
  in.goal_dir_W = 2.0;  // ignored by this form
  in.has_path = true;
  in.chosen_dir_W = 1.0;
  // inside the FOV: no dead zone, (1 - U) (0.3 - 1.0)^2
  EXPECT_NEAR(GazeCosts(p, in, 0.3).f1, 0.49, 1e-12);
  EXPECT_NEAR(GazeCosts(p, in, 1.0 - 2.5).f1, 6.25, 1e-12);
  // the angle is wrapped: 1.0 + 2 pi - 0.2 is 0.2 away
  EXPECT_NEAR(GazeCosts(p, in, 1.0 - 0.2 + 2.0 * kPi).f1, 0.04, 1e-12);
  // without a path the term is zero
  in.has_path = false;
  EXPECT_EQ(GazeCosts(p, in, 0.3).f1, 0.0);
  // the paper's f1 on the same input: G toward the goal, zero inside the FOV
  p.f1_target = F1Target::kGoal;
  EXPECT_EQ(GazeCosts(p, in, 2.3).f1, 0.0);
  EXPECT_NEAR(GazeCosts(p, in, 0.0).f1, 4.0 - 0.25 * kFov * kFov, 1e-12);
}

TEST(GazeForms, AuthorsF2IsLinearInTheLargerSpeedComponentWithoutDeadZone) {
  GazeParams p;
  p.f2_form = GazeForm::kAuthors;
  Sud sud(SudParams{});
  GazeInput in = FreeInput(sud);
  in.v_max_mps = 1.5;
  in.v_W = Eigen::Vector2d(0.9, 0.3);
  const double d_v = std::atan2(0.3, 0.9);
  // min(1, 0.9 / 1.5) = 0.6, (1 - U) = 1, the angle 0.5 inside the FOV
  EXPECT_NEAR(GazeCosts(p, in, d_v + 0.5).f2, 0.6 * 0.25, 1e-12);
  // saturates at v_max
  in.v_W = Eigen::Vector2d(0.0, -3.0);
  EXPECT_NEAR(GazeCosts(p, in, 0.0).f2, 1.0 * 0.25 * kPi * kPi, 1e-12);
  // off at or below 0.05 m/s per component
  in.v_W = Eigen::Vector2d(0.05, -0.04);
  EXPECT_EQ(GazeCosts(p, in, 2.0).f2, 0.0);
  // the paper's f2 at the example: 45 deg off at 1.5 m/s is G(pi/4) v^2
  p.f2_form = GazeForm::kPaper;
  in.v_W = Eigen::Vector2d(1.5, 0.0);
  EXPECT_NEAR(GazeCosts(p, in, kPi / 4).f2, 2.25 * (kPi * kPi / 16 - 0.25 * kFov * kFov), 1e-12);
  EXPECT_NEAR(kPi * kPi / 16 - 0.25 * kFov * kFov, 0.1295, 1e-4);  // G(45 deg) = 0.130 rad^2
}

TEST(GazeForms, AuthorsF3IsATriangularBonusFlooredAtTwice) {
  GazeParams p;
  p.f3_form = GazeForm::kAuthors;
  Sud sud(SudParams{});
  GazeInput in = FreeInput(sud);
  const double d = kPi / 8;
  // one obstacle at bearing 0 (2 m ahead), fast: no speed or distance weighting
  in.obstacles.push_back({Eigen::Vector2d(2.0, 0.0), Eigen::Vector2d(5.0, 0.0)});
  EXPECT_NEAR(GazeCosts(p, in, 0.0).f3, -1.0, 1e-12);
  EXPECT_NEAR(GazeCosts(p, in, d).f3, -2.0 / 3.0, 1e-12);
  EXPECT_NEAR(GazeCosts(p, in, -2.0 * d).f3, -1.0 / 3.0, 1e-12);
  EXPECT_NEAR(GazeCosts(p, in, 0.5 * d).f3, -5.0 / 6.0, 1e-12);
  EXPECT_NEAR(GazeCosts(p, in, 3.0 * d).f3, 0.0, 1e-12);
  EXPECT_EQ(GazeCosts(p, in, 3.5 * d).f3, 0.0);
  // wrapped: bearing pi and candidate -pi + d are one step apart
  in.obstacles[0].p_rel_W = Eigen::Vector2d(-1.0, 0.0);
  EXPECT_NEAR(GazeCosts(p, in, -kPi + d).f3, -2.0 / 3.0, 1e-12);
  // three obstacles on one bearing: -3, floored at -2
  in.obstacles.assign(3, {Eigen::Vector2d(0.0, 4.0), Eigen::Vector2d::Zero()});
  EXPECT_NEAR(GazeCosts(p, in, kPi / 2).f3, -2.0, 1e-12);
  // the planner weighs it with lambda3: a single bonus of -lambda3 at the bearing
  p.lambda1 = p.lambda2 = p.lambda4 = p.lambda5 = 0.0;
  p.lambda3 = 0.7;
  in.obstacles.resize(1);
  const GazeResult r = MakeGazePlanner("multi_objective", p)->Plan(in);
  EXPECT_NEAR(r.yaw_W, kPi / 2, 1e-12);
  EXPECT_NEAR(r.cost, -0.7, 1e-12);
}

// the example: flying at 1.5 m/s along x with a person abeam at 1.5 m
// closing at 2.3 m/s; the printed forms look 45 deg away from the flight
// direction, the authors' keep looking along it (hand-computed totals:
// 0 at 0 deg, 0.231 at 22.5, 0.592 at 45)
TEST(GazeForms, PersonAbeamPullsThePrintedFormAwayAndNotTheAuthors) {
  Sud sud(SudParams{});
  GazeInput in = FreeInput(sud);
  in.has_goal = true;
  in.goal_dir_W = 0.0;
  in.has_path = true;
  in.chosen_dir_W = 0.0;
  in.v_max_mps = 1.5;
  in.v_W = Eigen::Vector2d(1.5, 0.0);
  in.obstacles.push_back({Eigen::Vector2d(0.0, 1.5), Eigen::Vector2d(0.0, -2.3)});
  GazeParams p;
  const GazeResult paper = MakeGazePlanner("multi_objective", p)->Plan(in);
  EXPECT_NEAR(paper.yaw_W, kPi / 4, 1e-12);
  p.cost_form = GazeForm::kAuthors;
  const GazeResult authors = MakeGazePlanner("multi_objective", p)->Plan(in);
  EXPECT_NEAR(authors.yaw_W, 0.0, 1e-12);
  auto total = [&](double xi) {
    const GazeCostTerms f = GazeCosts(p, in, xi);
    return p.lambda1 * f.f1 + p.lambda2 * f.f2 + p.lambda3 * f.f3 + p.lambda4 * f.f4 + p.lambda5 * f.f5;
  };
  const double d = kPi / 8;
  EXPECT_NEAR(total(d), 0.9 * d * d + 0.4 * d * d + 0.2 * d * d, 1e-12);  // f3: 3 steps away, 0
  EXPECT_NEAR(total(2 * d), (0.9 + 0.4 + 0.2) * 4 * d * d - 1.0 / 3.0, 1e-12);
}

TEST(GazePlannerFactory, UnknownNameListsTheValidOnes) {
  try {
    MakeGazePlanner("spiral", GazeParams{});
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("\"spiral\""));
    EXPECT_THAT(e.what(), ::testing::HasSubstr("multi_objective, velocity"));
  }
  GazeParams bad;
  bad.resolution_rad = 0.0;
  EXPECT_THROW(MakeGazePlanner("velocity", bad), std::invalid_argument);
  EXPECT_EQ(MakeGazePlanner("velocity", GazeParams{})->Name(), "velocity");
  EXPECT_EQ(MakeGazePlanner("multi_objective", GazeParams{})->Name(), "multi_objective");
}

TEST(VelocityPlanner, TargetsThePlannedFlightDirectionAndTheGoalWhenHovering) {
  GazeParams p;
  auto planner = MakeGazePlanner("velocity", p);
  GazeInput in;
  in.reference_yaw_rad = 0.3;
  in.current_rad = 0.0;
  in.v_planned_W = Eigen::Vector2d(0.0, 1.0);  // d_v = pi/2
  GazeResult r = planner->Plan(in);
  EXPECT_NEAR(r.angle_rad, kPi / 2 - 0.3, 1e-12);
  EXPECT_NEAR(r.yaw_W, kPi / 2, 1e-12);
  // behind the body, near the cable stop: the admissible hinge angle nearest the current one
  in.reference_yaw_rad = 0.0;
  in.v_planned_W = Eigen::Vector2d(-1.0, -0.1);  // d_v just beyond -pi+... = about 3.04 rad wrapped negative
  in.current_rad = 3.0;
  r = planner->Plan(in);
  EXPECT_NEAR(r.angle_rad, std::atan2(-0.1, -1.0) + 2.0 * kPi, 1e-12);  // 3.24 <= pi + delta
  in.current_rad = -3.0;
  r = planner->Plan(in);
  EXPECT_NEAR(r.angle_rad, std::atan2(-0.1, -1.0), 1e-12);
  // hovering without a goal: hold the last target
  in.v_planned_W = Eigen::Vector2d(0.05, 0.1);
  in.v_W = Eigen::Vector2d(1.0, 0.0);  // the measured velocity plays no part
  in.last_planned_rad = 1.234;
  EXPECT_NEAR(planner->Plan(in).angle_rad, 1.234, 1e-15);
  // hovering with a goal: look where it is to fly, the goal direction
  in.has_goal = true;
  in.goal_dir_W = -1.0;
  in.current_rad = 0.0;
  EXPECT_NEAR(planner->Plan(in).yaw_W, -1.0, 1e-12);
  in.has_goal = false;
  // free domain: world yaw unwrapped next to the current angle
  auto free_planner = MakeGazePlanner("velocity", p);
  in.coordinate = GazeCoordinate::kWorldYaw;
  in.v_planned_W = Eigen::Vector2d(-1.0, 0.1);
  in.current_rad = -3.0 + 4.0 * kPi;
  r = free_planner->Plan(in);
  EXPECT_NEAR(r.angle_rad, std::atan2(0.1, -1.0) + 2.0 * kPi, 1e-12);
  EXPECT_NEAR(r.yaw_W, std::atan2(0.1, -1.0), 1e-12);
}

// ---- closed loops: SUD + planner + a rate-limited angle, 30 Hz, no simulator

struct LoopLog {
  std::vector<double> t, cam_yaw;  // camera yaw in W per step
  std::vector<char> covered;       // (16) directions that were in the FOV
};

struct World {
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();  // robot velocity
  bool has_goal = false;
  double goal_dir_W = 0.0;
  std::function<std::vector<GazeObstacle>(double t, const Eigen::Vector2d& p_W)> obstacles;
};

// the planner's parameters and the coordinate it plans in
struct LoopGaze {
  GazeParams params;
  GazeCoordinate coordinate = GazeCoordinate::kHinge;
};

LoopLog RunLoop(const std::string& planner_name, const LoopGaze& g, const SudParams& sp,
                const World& w, double duration_s) {
  Sud sud(sp);
  const GazeParams& gp = g.params;
  auto planner = MakeGazePlanner(planner_name, gp);
  LoopLog log;
  log.covered.assign(16, 0);
  const bool limited = g.coordinate == GazeCoordinate::kHinge;
  const double body_yaw = 0.0;  // servo paradigm: body yaw held
  double angle = 0.0;           // hinge (limited) or camera world yaw (free)
  double last = 0.0;
  Eigen::Vector2d p_W = Eigen::Vector2d::Zero();
  for (int k = 0; k * kDt < duration_s; ++k) {
    const double t = k * kDt;
    GazeInput in;
    in.coordinate = g.coordinate;
    in.sud = &sud;
    in.hfov_rad = kFov;
    in.reference_yaw_rad = limited ? body_yaw : angle;
    in.current_rad = angle;
    in.last_planned_rad = last;
    in.has_goal = w.has_goal;
    in.goal_dir_W = w.goal_dir_W;
    in.v_W = w.v_W;
    in.v_planned_W = w.v_W;  // the kinematic robot flies its plan exactly
    if (w.obstacles) in.obstacles = w.obstacles(t, p_W);
    const GazeResult r = planner->Plan(in);
    last = r.angle_rad;
    // realise the angle under the rate limit
    angle += std::clamp(r.angle_rad - angle, -kRate * kDt, kRate * kDt);
    if (limited) {
      EXPECT_GE(angle, -kPi - gp.resolution_rad - 1e-9);  // the cable stop
      EXPECT_LE(angle, kPi + gp.resolution_rad + 1e-9);
    }
    const Eigen::Vector2d dp = w.v_W * kDt;
    p_W += dp;
    const double cam_yaw = limited ? body_yaw + angle : angle;
    sud.Update(Eigen::Vector3d(dp.x(), dp.y(), 0.0), cam_yaw, kFov);
    log.t.push_back(t);
    log.cam_yaw.push_back(WrapPi(cam_yaw));
    for (int i = 0; i < 16; ++i)
      if (std::abs(AngleDiff(i * kPi / 8, cam_yaw)) <= 0.5 * kFov) log.covered[static_cast<std::size_t>(i)] = 1;
  }
  return log;
}

SudParams Nearest() { return SudParams{}; }  // the default hit rule

LoopGaze Domain(const std::string& d) {
  LoopGaze g;
  g.coordinate = d == "limited" ? GazeCoordinate::kHinge : GazeCoordinate::kWorldYaw;
  return g;
}

int Covered(const LoopLog& log) {
  return static_cast<int>(std::count(log.covered.begin(), log.covered.end(), 1));
}

// hovering, no goal, no obstacles: f4 and f5 scan the whole circle
TEST(GazeClosedLoop, HoveringScansAllDirectionsWithin20s) {
  for (const std::string d : {"limited", "free"}) {
    const LoopLog log = RunLoop("multi_objective", Domain(d), Nearest(), World{}, 20.0);
    EXPECT_EQ(Covered(log), 16) << d;
    // time until every direction was in view once
    std::vector<char> seen(16, 0);
    double t_all = -1.0;
    for (std::size_t k = 0; k < log.t.size() && t_all < 0.0; ++k) {
      for (int i = 0; i < 16; ++i)
        if (std::abs(AngleDiff(i * kPi / 8, log.cam_yaw[k])) <= 0.5 * kFov) seen[static_cast<std::size_t>(i)] = 1;
      if (std::count(seen.begin(), seen.end(), 1) == 16) t_all = log.t[k];
    }
    RecordProperty("full_coverage_s_" + d, std::to_string(t_all));
    EXPECT_GT(t_all, 0.0) << d;
  }
}

// a finding: with eq:hit as printed ("half_fov") and an 80 deg FOV, the three
// directions in view saturate together, one step of delta costs lambda5
// delta^2 = 0.062 while f4 can save at most lambda4 = 0.1 only if the
// neighbour's U is below 0.38: the camera stares. Hence SudParams::hit_rule
// defaults to "nearest".
TEST(GazeClosedLoop, HalfFovHitRuleStaresWithTheTableCoefficients) {
  SudParams half_fov;
  half_fov.hit_rule = SudHitRule::kHalfFov;
  const LoopLog log = RunLoop("multi_objective", Domain("limited"), half_fov, World{}, 20.0);
  EXPECT_EQ(Covered(log), 3);
  // and at 1.5 m/s with the goal to the side it settles with d_v outside the FOV
  World w;
  w.v_W = Eigen::Vector2d(1.5, 0.0);
  w.has_goal = true;
  w.goal_dir_W = kPi / 2;
  const LoopLog fast = RunLoop("multi_objective", Domain("limited"), half_fov, w, 20.0);
  int in = 0, n = 0;
  for (std::size_t k = 0; k < fast.t.size(); ++k) {
    if (fast.t[k] < 2.0) continue;
    in += std::abs(fast.cam_yaw[k]) <= 0.5 * kFov ? 1 : 0;
    ++n;
  }
  RecordProperty("half_fov_flight_dir_in_view", std::to_string(static_cast<double>(in) / n));
  EXPECT_LT(static_cast<double>(in) / n, 0.5);
}

// hovering with a goal: the camera rotates in a band around the goal direction
TEST(GazeClosedLoop, HoveringWithGoalStaysAroundIt) {
  for (const std::string d : {"limited", "free"}) {
    World w;
    w.has_goal = true;
    w.goal_dir_W = 1.0;
    const LoopLog log = RunLoop("multi_objective", Domain(d), Nearest(), w, 20.0);
    double max_off = 0.0;
    int goal_in_view = 0, n = 0;
    for (std::size_t k = 0; k < log.t.size(); ++k) {
      if (log.t[k] < 3.0) continue;  // transient from yaw 0
      const double off = std::abs(AngleDiff(log.cam_yaw[k], w.goal_dir_W));
      max_off = std::max(max_off, off);
      goal_in_view += off <= 0.5 * kFov ? 1 : 0;
      ++n;
    }
    RecordProperty("goal_max_offset_rad_" + d, std::to_string(max_off));
    RecordProperty("goal_in_view_" + d, std::to_string(static_cast<double>(goal_in_view) / n));
    EXPECT_LT(max_off, 1.2) << d;  // within a band of about +-70 deg
    EXPECT_GT(goal_in_view, n / 2) << d;
    EXPECT_LT(Covered(log), 16) << d;  // and no longer scans the whole circle
  }
}

// a pedestrian walks at 1.2 m/s from 8 m behind the hovering robot, passing 0.5 m beside it
std::vector<GazeObstacle> PedestrianFromBehind(double t, const Eigen::Vector2d& p_W) {
  const Eigen::Vector2d v(1.2, 0.0);
  const Eigen::Vector2d ped = Eigen::Vector2d(-8.0, 0.5) + v * t;
  return {{ped - p_W, v}};
}

double PedestrianInView(const LoopLog& log, bool relative_to_approach_only) {
  int in = 0, n = 0;
  for (std::size_t k = 0; k < log.t.size(); ++k) {
    const Eigen::Vector2d rel = PedestrianFromBehind(log.t[k], Eigen::Vector2d::Zero())[0].p_rel_W;
    if (relative_to_approach_only && (rel.x() > -1.0 || rel.norm() > 6.0)) continue;
    in += std::abs(AngleDiff(std::atan2(rel.y(), rel.x()), log.cam_yaw[k])) <= 0.5 * kFov ? 1 : 0;
    ++n;
  }
  return n > 0 ? static_cast<double>(in) / n : 0.0;
}

TEST(GazeClosedLoop, PedestrianFromBehindPullsTheGaze) {
  for (const std::string d : {"limited", "free"}) {
    World with, without;
    with.obstacles = PedestrianFromBehind;
    const LoopLog a = RunLoop("multi_objective", Domain(d), Nearest(), with, 9.0);
    const LoopLog b = RunLoop("multi_objective", Domain(d), Nearest(), without, 9.0);
    // while it approaches (6 m to 1 m behind), it is in view nearly all the time
    // (scanning alone looks behind part of the time too)
    RecordProperty("ped_in_view_" + d, std::to_string(PedestrianInView(a, true)));
    RecordProperty("ped_in_view_control_" + d, std::to_string(PedestrianInView(b, true)));
    EXPECT_GT(PedestrianInView(a, true), 0.8) << d;
    EXPECT_GT(PedestrianInView(a, true), PedestrianInView(b, true) + 0.25) << d;
  }
  // with a goal ahead (f1) the gaze is pulled towards it, not onto it: the
  // mean offset shrinks against the same run without the pedestrian
  World with, without;
  with.has_goal = without.has_goal = true;
  with.obstacles = PedestrianFromBehind;
  const LoopLog a = RunLoop("multi_objective", Domain("limited"), Nearest(), with, 9.0);
  const LoopLog b = RunLoop("multi_objective", Domain("limited"), Nearest(), without, 9.0);
  auto mean_off = [](const LoopLog& log) {
    double s = 0.0;
    int n = 0;
    for (std::size_t k = 0; k < log.t.size(); ++k) {
      const Eigen::Vector2d rel = PedestrianFromBehind(log.t[k], Eigen::Vector2d::Zero())[0].p_rel_W;
      if (rel.x() > -1.0 || rel.norm() > 6.0) continue;
      s += std::abs(AngleDiff(std::atan2(rel.y(), rel.x()), log.cam_yaw[k]));
      ++n;
    }
    return s / n;
  };
  RecordProperty("goal_case_mean_offset_rad", std::to_string(mean_off(a)));
  RecordProperty("goal_case_mean_offset_control_rad", std::to_string(mean_off(b)));
  EXPECT_LT(mean_off(a), mean_off(b) - 0.5);
}

// flying at 1.5 m/s with the goal 90 deg to the side: f2 keeps the flight direction in view
TEST(GazeClosedLoop, FastFlightDirectionDominates) {
  for (const std::string d : {"limited", "free"}) {
    World w;
    w.v_W = Eigen::Vector2d(1.5, 0.0);
    w.has_goal = true;
    w.goal_dir_W = kPi / 2;
    const LoopLog log = RunLoop("multi_objective", Domain(d), Nearest(), w, 20.0);
    int in = 0, n = 0;
    for (std::size_t k = 0; k < log.t.size(); ++k) {
      if (log.t[k] < 2.0) continue;
      in += std::abs(log.cam_yaw[k]) <= 0.5 * kFov ? 1 : 0;
      ++n;
    }
    RecordProperty("flight_dir_in_view_" + d, std::to_string(static_cast<double>(in) / n));
    EXPECT_GT(static_cast<double>(in) / n, 0.9) << d;
  }
}

TEST(GazeClosedLoop, VelocityPlannerFollowsTheFlightDirection) {
  World w;
  w.v_W = Eigen::Vector2d(0.0, -1.0);
  const LoopLog log = RunLoop("velocity", Domain("limited"), Nearest(), w, 3.0);
  EXPECT_NEAR(log.cam_yaw.back(), -kPi / 2, 1e-9);
}

TEST(GazeClosedLoop, Deterministic) {
  World w;
  w.obstacles = PedestrianFromBehind;
  const LoopLog a = RunLoop("multi_objective", Domain("limited"), Nearest(), w, 5.0);
  const LoopLog b = RunLoop("multi_objective", Domain("limited"), Nearest(), w, 5.0);
  EXPECT_EQ(a.cam_yaw, b.cam_yaw);
}

}  // namespace
}  // namespace asaa::core
