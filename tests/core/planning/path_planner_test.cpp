#include "core/planning/path_planner.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>
#include <gmock/gmock.h>
#include <gtest/gtest.h>

namespace asaa::core {
namespace {

using ::asaa::core::kPi;

// analytic static world: axis-aligned boxes inside a mapped cube, distance
// truncated like the EDF
class BoxWorld : public StaticDistance {
 public:
  struct Box {
    Eigen::Vector3d lo, hi;
  };
  explicit BoxWorld(double half_extent_m = 20.0, double truncation_m = 0.8)
      : half_(half_extent_m), trunc_(truncation_m) {}
  void Add(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { boxes_.push_back({lo, hi}); }
  // a region never seen: inside the mapped cube but not observed free
  void AddUnseen(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) { unseen_.push_back({lo, hi}); }
  bool Distance(const Eigen::Vector3d& p, double* d) const override {
    if ((p.cwiseAbs().array() > half_).any()) return false;
    double best = trunc_;
    for (const Box& b : boxes_) {
      const Eigen::Vector3d q = p.cwiseMax(b.lo).cwiseMin(b.hi);
      best = std::min(best, (p - q).norm());
    }
    *d = best;
    return true;
  }
  bool ObservedFree(const Eigen::Vector3d& p) const override {
    if ((p.cwiseAbs().array() > half_).any()) return false;
    for (const Box& b : unseen_) {
      if ((p.array() >= b.lo.array()).all() && (p.array() <= b.hi.array()).all()) return false;
    }
    return true;
  }

 private:
  double half_, trunc_;
  std::vector<Box> boxes_, unseen_;
};

ObstaclePrediction Pedestrian(const Eigen::Vector3d& p_xy, const Eigen::Vector3d& v, double t0) {
  ObstaclePrediction o;
  o.id = 1;
  o.stamp_s = t0;
  o.p_W = Eigen::Vector3d(p_xy.x(), p_xy.y(), 0.875);
  o.v_W = v;
  o.P_W = 0.05 * Eigen::Matrix3d::Identity();
  o.radius_m = 0.3;
  o.height_m = 1.75;
  return o;
}

PlannerState Hover(const Eigen::Vector3d& p) {
  PlannerState s;
  s.p_W = p;
  return s;
}

// the covariance time the planner uses (growth capped)
double CovT(const PlannerParams& P, double t) { return std::min(t, P.covariance_growth_cap_s); }

// samples of the chosen primitive at the planner's check interval
std::vector<std::pair<double, Eigen::Vector3d>> Samples(const PlanResult& r, double dt) {
  std::vector<std::pair<double, Eigen::Vector3d>> out;
  const double T = r.primitive.Duration();
  const int K = static_cast<int>(std::ceil(T / dt - 1e-9));
  for (int k = 0; k <= K; ++k) {
    const double t = std::min(k * dt, T);
    out.emplace_back(t, r.primitive.Position(t));
  }
  return out;
}

TEST(PathPlanner, CandidatesLieInTheSampleRegionSortedByCost) {
  PlannerParams P;
  PathPlanner planner(P);
  BoxWorld world;
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 3, 1.5);
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, {});
  // the l_vis ring, then the fallback ring
  ASSERT_EQ(r.candidates.size(), static_cast<size_t>(P.num_yaw_samples * 3 * 2));
  const Eigen::Vector3d l1 = goal - p;
  for (size_t i = 0; i < r.candidates.size(); ++i) {
    const Eigen::Vector3d l2 = r.candidates[i].end_W - p;
    EXPECT_LE(l2.norm(), P.l_vis_m + 1e-12);
    const double ang = std::atan2(l1.cross(l2).norm(), l1.dot(l2));
    EXPECT_LE(ang, P.theta_val_rad + 1e-9);  // eq:smaple region (boundary included)
    EXPECT_EQ(r.candidates[i].fallback, i >= r.candidates.size() / 2);
    if (i > 0 && r.candidates[i - 1].fallback == r.candidates[i].fallback) {
      EXPECT_LE(r.candidates[i - 1].cost, r.candidates[i].cost);
    }
  }
}

TEST(PathPlanner, FreeSpaceHeadsStraightToTheGoal) {
  PlannerParams P;
  PathPlanner planner(P);
  BoxWorld world;
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(r.has_path);
  EXPECT_EQ(r.chosen, 0);
  EXPECT_NEAR((r.candidates[0].end_W - Eigen::Vector3d(1.5, 0, 1.5)).norm(), 0.0, 1e-12);
  // the primitive ends there, moving towards the goal at cruise speed
  EXPECT_NEAR((r.primitive.Position(r.primitive.Duration()) - r.candidates[0].end_W).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.primitive.Velocity(r.primitive.Duration()).x(), P.speed_mps, 1e-9);
  // only the winner was checked
  for (size_t i = 1; i < r.candidates.size(); ++i) EXPECT_FALSE(r.candidates[i].checked);
  ASSERT_TRUE(planner.last_direction_W().has_value());
  EXPECT_NEAR(planner.last_direction_W()->x(), 1.0, 1e-12);
}

TEST(PathPlanner, StopsAtAGoalWithinVisibleDistance) {
  PlannerParams P;
  PathPlanner planner(P);
  BoxWorld world;
  const Eigen::Vector3d p(0, 0, 1.5), goal(0.8, 0.6, 1.5);
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(r.has_path);
  const double T = r.primitive.Duration();
  EXPECT_NEAR((r.primitive.Position(T) - goal).norm(), 0.0, 1e-9);
  EXPECT_NEAR(r.primitive.Velocity(T).norm(), 0.0, 1e-9);
  EXPECT_FALSE(r.goal_reached);
  const PlanResult at = planner.Plan(0.0, Hover(goal + Eigen::Vector3d(0.1, 0, 0)), goal, world, {});
  EXPECT_TRUE(at.goal_reached);
  ASSERT_TRUE(at.has_path);
  EXPECT_NEAR((at.primitive.Position(at.primitive.Duration()) - goal).norm(), 0.0, 1e-9);
}

TEST(PathPlanner, WallGoesAround) {
  PlannerParams P;
  PathPlanner planner(P);
  BoxWorld world;
  world.Add(Eigen::Vector3d(1.6, -1.0, 0.0), Eigen::Vector3d(1.9, 1.0, 4.0));
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(r.has_path);
  EXPECT_GT(r.chosen, 0);
  EXPECT_EQ(r.candidates[0].reason, kPlanStatic);
  for (int i = 0; i < r.chosen; ++i) {
    EXPECT_TRUE(r.candidates[i].checked);
    EXPECT_FALSE(r.candidates[i].safe);
  }
  EXPECT_GT(std::abs(r.candidates[r.chosen].end_W.y()), 0.5);
  // every sample of the chosen primitive is clear of the wall by D_min
  for (const auto& [t, q] : Samples(r, P.check_dt_s)) {
    double d = 0.0;
    ASSERT_TRUE(world.Distance(q, &d));
    EXPECT_GT(d, P.d_min_static_m) << "t " << t;
  }
}

// with our capped covariance growth and with the paper's uncapped eq:Sigma
TEST(PathPlanner, PedestrianCrossingKeepsMahalanobisAboveThreshold) {
  for (double cap : {1.0, 0.0}) {
    PlannerParams P;
    P.covariance_growth_cap_s = cap;
    PathPlanner planner(P);
    BoxWorld world;
    const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
    // walking across the straight path from the right
    const std::vector<ObstaclePrediction> peds = {
        Pedestrian(Eigen::Vector3d(1.8, -1.6, 0), Eigen::Vector3d(0, 1.2, 0), 0.0)};
    const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, peds);
    ASSERT_TRUE(r.has_path) << cap;
    EXPECT_EQ(r.candidates[0].reason, kPlanDynamic) << cap;
    EXPECT_GT(r.chosen, 0);
    for (const auto& [t, q] : Samples(r, P.check_dt_s)) {
      if (t == 0.0) continue;
      const double tc = cap > 0.0 ? std::min(t, cap) : t;
      EXPECT_GT(SquaredMahalanobisToCylinder(peds[0], q, t, tc), P.d_min_dynamic)
          << "t " << t << " cap " << cap;
    }
  }
}

std::string Reasons(const PlanResult& r) {
  std::string s;
  for (const auto& c : r.candidates) s += std::to_string(c.reason);
  return s;
}

TEST(PathPlanner, BoxedInAheadWithPedestrianPicksPosterolateral) {
  PlannerParams P;
  // the authors' variant: from hover, an end velocity toward the goal gets away faster
  // than eq:Sigma grows; with the default (along the candidate) this scene has no path
  P.end_velocity_toward_goal = true;
  PathPlanner planner(P);
  BoxWorld world;
  world.Add(Eigen::Vector3d(1.0, -4.0, 0.0), Eigen::Vector3d(1.3, 4.0, 4.0));   // ahead
  world.Add(Eigen::Vector3d(-0.2, -1.3, 0.0), Eigen::Vector3d(1.3, -1.0, 4.0));  // right side
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
  // a pedestrian approaching from the left
  const std::vector<ObstaclePrediction> peds = {
      Pedestrian(Eigen::Vector3d(0.3, 2.6, 0), Eigen::Vector3d(0, -1.2, 0), 0.0)};
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, peds);
  ASSERT_TRUE(r.has_path);
  const PlanCandidate& c = r.candidates[r.chosen];
  EXPECT_GT(c.angle_to_goal_rad, kPi / 2.0);
  EXPECT_LT(c.end_W.x(), p.x());
}

TEST(PathPlanner, EscapesFromInsideDminByTheNonDecreasingRule) {
  PlannerParams P;
  P.robot_radius_m = 0.0;  // the paper's geometry: the rule on the pedestrian's own cylinder
  // the authors' variant: from hover, an end velocity toward the goal gets away faster
  // than eq:Sigma grows; with the default (along the candidate) this scene has no path
  P.end_velocity_toward_goal = true;
  PathPlanner planner(P);
  BoxWorld world;
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
  // standing 0.15 m in front of the robot's path (surface to robot)
  std::vector<ObstaclePrediction> peds = {
      Pedestrian(Eigen::Vector3d(0.45, 0, 0), Eigen::Vector3d::Zero(), 0.0)};
  ASSERT_LT(SquaredMahalanobisToCylinder(peds[0], p, 0.0), P.d_min_dynamic);
  const PlanResult r = planner.Plan(0.0, Hover(p), goal, world, peds);
  ASSERT_TRUE(r.has_path) << Reasons(r);
  EXPECT_EQ(r.candidates[0].reason, kPlanDynamic);
  // the chosen primitive starts inside the threshold and never gets closer there
  const auto s = Samples(r, P.check_dt_s);
  double prev = SquaredMahalanobisToCylinder(peds[0], s[0].second, 0.0);
  bool used_rule = false;
  for (size_t k = 1; k < s.size(); ++k) {
    const double dm = SquaredMahalanobisToCylinder(peds[0], s[k].second, s[k].first, CovT(P, s[k].first));
    if (dm <= P.d_min_dynamic) {
      EXPECT_GE(dm, prev) << "t " << s[k].first;
      used_rule = true;
    }
    prev = dm;
  }
  EXPECT_TRUE(used_rule);
  // and it leads away from the pedestrian
  EXPECT_LT(r.candidates[r.chosen].end_W.x(), 0.5);
}

TEST(PathPlanner, FullyBoxedHasNoPath) {
  PlannerParams P;
  PathPlanner planner(P);
  BoxWorld world;
  // walls 0.9 m around the robot, floor to 4 m
  world.Add(Eigen::Vector3d(0.9, -2, 0), Eigen::Vector3d(1.2, 2, 4));
  world.Add(Eigen::Vector3d(-1.2, -2, 0), Eigen::Vector3d(-0.9, 2, 4));
  world.Add(Eigen::Vector3d(-2, 0.9, 0), Eigen::Vector3d(2, 1.2, 4));
  world.Add(Eigen::Vector3d(-2, -1.2, 0), Eigen::Vector3d(2, -0.9, 4));
  const PlanResult r = planner.Plan(0.0, Hover(Eigen::Vector3d(0, 0, 1.5)),
                                    Eigen::Vector3d(10, 0, 1.5), world, {});
  EXPECT_FALSE(r.has_path);
  EXPECT_EQ(r.chosen, -1);
  for (const PlanCandidate& c : r.candidates) {
    EXPECT_TRUE(c.checked);
    EXPECT_FALSE(c.safe);
    EXPECT_NE(c.reason, kPlanOk);
  }
  EXPECT_FALSE(planner.last_direction_W().has_value());
}

TEST(PathPlanner, TrappedBetweenWallsAFallbackHopEndsAtRest) {
  // walls 1.3 m around: every 1.5 m candidate ends within D_min of a wall,
  // every 0.75 m one stays clear of them
  BoxWorld world;
  world.Add(Eigen::Vector3d(1.3, -3, 0), Eigen::Vector3d(1.6, 3, 4));
  world.Add(Eigen::Vector3d(-1.6, -3, 0), Eigen::Vector3d(-1.3, 3, 4));
  world.Add(Eigen::Vector3d(-3, 1.3, 0), Eigen::Vector3d(3, 1.6, 4));
  world.Add(Eigen::Vector3d(-3, -1.6, 0), Eigen::Vector3d(3, -1.3, 4));
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);

  PlannerParams fixed;
  fixed.fallback_lengths_m = {};
  const PlanResult none = PathPlanner(fixed).Plan(0.0, Hover(p), goal, world, {});
  EXPECT_FALSE(none.has_path) << Reasons(none);

  PlannerParams P;
  ASSERT_EQ(P.fallback_lengths_m, std::vector<double>{0.75});
  const PlanResult r = PathPlanner(P).Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(r.has_path) << Reasons(r);
  const PlanCandidate& c = r.candidates[r.chosen];
  EXPECT_TRUE(c.fallback);
  EXPECT_NEAR((c.end_W - p).norm(), 0.75, 1e-9);
  EXPECT_NEAR(c.end_W.x(), 0.75, 1e-9);  // the cheapest one: straight at the goal
  // every l_vis candidate was tried, and rejected, before it
  for (int i = 0; i < r.chosen; ++i) {
    EXPECT_FALSE(r.candidates[i].fallback);
    EXPECT_EQ(r.candidates[i].reason, kPlanStatic);
  }
  EXPECT_NEAR(r.primitive.Velocity(r.primitive.Duration()).norm(), 0.0, 1e-9);
  for (const auto& [t, q] : Samples(r, P.check_dt_s)) {
    double d = 0.0;
    ASSERT_TRUE(world.Distance(q, &d));
    EXPECT_GT(d, P.d_min_static_m) << "t " << t;
  }
}

TEST(PathPlanner, OutsideTheMapIsUnsafe) {
  PlannerParams P;
  P.fallback_lengths_m = {};  // a 0.75 m hop would stay inside
  PathPlanner planner(P);
  BoxWorld world(1.0);  // mapped cube of +-1 m: every candidate leaves it
  const PlanResult r = planner.Plan(0.0, Hover(Eigen::Vector3d(0, 0, 0.9)),
                                    Eigen::Vector3d(10, 0, 0.9), world, {});
  EXPECT_FALSE(r.has_path);
  EXPECT_EQ(r.candidates[0].reason, kPlanOutsideMap);
}

TEST(PathPlanner, ChangeCostPrefersTheLastDirection) {
  PlannerParams P;
  P.k_change = 5.0;
  PathPlanner planner(P);
  BoxWorld world;
  planner.set_last_direction_W(Eigen::Vector3d(0, 1, 0));
  const PlanResult r = planner.Plan(0.0, Hover(Eigen::Vector3d(0, 0, 1.5)),
                                    Eigen::Vector3d(10, 0, 1.5), world, {});
  ASSERT_TRUE(r.has_path);
  EXPECT_GT(r.candidates[r.chosen].yaw_offset_rad, 0.5);  // pulled towards +y
  planner.ResetMemory();
  const PlanResult r2 = planner.Plan(0.0, Hover(Eigen::Vector3d(0, 0, 1.5)),
                                     Eigen::Vector3d(10, 0, 1.5), world, {});
  EXPECT_NEAR(r2.candidates[r2.chosen].yaw_offset_rad, 0.0, 1e-12);
}

TEST(PathPlanner, CylinderHeightRuleAndRadialCorrection) {
  ObstaclePrediction o = Pedestrian(Eigen::Vector3d(0, 0, 0), Eigen::Vector3d::Zero(), 0.0);
  o.P_W = Eigen::Matrix3d::Identity();
  o.accel_var.setZero();
  // beside the cylinder at mid height: (1.0 - 0.3)^2
  EXPECT_NEAR(SquaredMahalanobisToCylinder(o, Eigen::Vector3d(1.0, 0, 0.5), 0.0), 0.49, 1e-12);
  // above the top (z = 1.75): height clamped to the top, then the radial correction
  EXPECT_NEAR(SquaredMahalanobisToCylinder(o, Eigen::Vector3d(0, 0, 2.75), 0.0), 0.49, 1e-12);
  // inside the radius: zero
  EXPECT_EQ(SquaredMahalanobisToCylinder(o, Eigen::Vector3d(0.2, 0, 1.0), 0.0), 0.0);
}

TEST(PathPlanner, RejectsBadParameters) {
  PlannerParams P;
  P.z_min_m = 3.0;
  P.z_max_m = 1.0;
  try {
    PathPlanner planner(P);
    FAIL() << "no throw";
  } catch (const std::invalid_argument& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("z_min_m must be below z_max_m"));
  }
}

TEST(PathPlanner, NonFiniteStateHasNoPath) {
  PathPlanner planner{PlannerParams{}};
  BoxWorld world;
  PlannerState s = Hover(Eigen::Vector3d(0, 0, 1.5));
  s.v_W.x() = std::nan("");
  const PlanResult r = planner.Plan(0.0, s, Eigen::Vector3d(10, 0, 1.5), world, {});
  EXPECT_FALSE(r.has_path);
}

}  // namespace
}  // namespace asaa::core

namespace asaa::core {
namespace {

// a straight primitive from rest at p0 to rest at pf in T seconds
MotionPrimitive Straight(const Eigen::Vector3d& p0, const Eigen::Vector3d& pf, double T) {
  const Eigen::Vector3d z = Eigen::Vector3d::Zero();
  return MotionPrimitive::Solve(p0, z, z, pf, z, z, T);
}

TEST(PathPlanner, APrimitiveIntoNeverSeenSpaceIsRejectedWithRejectAndAcceptedWithFree) {
  BoxWorld world;
  world.AddUnseen(Eigen::Vector3d(0.6, -0.4, 0.0), Eigen::Vector3d(3.0, 0.4, 4.0));  // ahead, never seen
  const Eigen::Vector3d p(0, 0, 1.5), goal(10, 0, 1.5);
  PlannerParams P;
  ASSERT_EQ(P.unknown_space, UnknownSpace::kReject);
  PathPlanner reject(P);
  const PlanResult r = reject.Plan(0.0, Hover(p), goal, world, {});
  EXPECT_EQ(r.candidates[0].reason, kPlanUnseen);
  ASSERT_TRUE(r.has_path);  // around the unseen region
  EXPECT_GT(r.chosen, 0);
  const MotionPrimitive straight = Straight(p, p + Eigen::Vector3d(1.5, 0, 0), 2.0);
  EXPECT_EQ(reject.CheckPrimitive(0.0, straight, world, {}), kPlanUnseen);
  P.unknown_space = UnknownSpace::kFree;
  PathPlanner free_planner(P);
  const PlanResult f = free_planner.Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(f.has_path);
  EXPECT_EQ(f.chosen, 0);
  EXPECT_EQ(free_planner.CheckPrimitive(0.0, straight, world, {}), kPlanOk);
}

TEST(PathPlanner, TheRobotsOwnVolumeCountsAsSeen) {
  // everything within 0.3 m of the robot unseen (behind and beside its camera)
  BoxWorld world;
  world.AddUnseen(Eigen::Vector3d(-0.3, -0.3, 1.2), Eigen::Vector3d(0.3, 0.3, 1.8));
  const Eigen::Vector3d p(0, 0, 1.5);
  const MotionPrimitive m = Straight(p, p + Eigen::Vector3d(1.5, 0, 0), 2.0);
  PlannerParams P;
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, m, world, {}), kPlanOk);
  P.self_box_m.setZero();
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, m, world, {}), kPlanUnseen);
  // the exemption is around the start only: the same cube 1 m ahead blocks the path
  BoxWorld ahead;
  ahead.AddUnseen(Eigen::Vector3d(0.7, -0.3, 1.2), Eigen::Vector3d(1.3, 0.3, 1.8));
  EXPECT_EQ(PathPlanner(PlannerParams{}).CheckPrimitive(0.0, m, ahead, {}), kPlanUnseen);
}

TEST(PathPlanner, AnEndPointInsideDminPassesByThePapersRuleAndFailsByTheAuthors) {
  // a wall 0.2 m to the right; the primitive moves away from it, not out of D_min
  BoxWorld world;
  world.Add(Eigen::Vector3d(-5.0, -2.0, 0.0), Eigen::Vector3d(5.0, -0.2, 4.0));
  const Eigen::Vector3d p(0, 0, 1.5);
  const MotionPrimitive m = Straight(p, p + Eigen::Vector3d(1.5, 0.1, 0), 2.0);
  double prev = 0.0;
  for (int k = 0; k <= 40; ++k) {
    double d = 0.0;
    ASSERT_TRUE(world.Distance(m.Position(0.05 * k), &d));
    ASSERT_GE(d, prev - 1e-12) << k;  // never closer
    prev = d;
  }
  PlannerParams P;
  ASSERT_LT(prev, P.d_min_static_m);
  EXPECT_EQ(P.end_point_rule, EndPointRule::kPaper);
  // eq:collision free_discrete: every sample, the end included, is above D_min or not closer
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, m, world, {}), kPlanOk);
  // the authors' collision_checking_with_fence tests the end point first
  P.end_point_rule = EndPointRule::kAuthors;
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, m, world, {}), kPlanStatic);
  // ending clear of D_min, the same start passes by either rule
  const MotionPrimitive out = Straight(p, p + Eigen::Vector3d(1.2, 0.5, 0), 2.0);
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, out, world, {}), kPlanOk);
}

TEST(PathPlanner, ARobotInACorridorNarrowerThanTwiceDminLeavesItOnlyByThePapersRule) {
  // walls 0.4 m either side of the robot, 3 m long, open ahead: every point of
  // the corridor is inside D_min (0.5 m), as where control error carries the
  // robot between two obstacles (Sec. III-E's reason for the second condition)
  BoxWorld world;
  world.Add(Eigen::Vector3d(-3.0, 0.4, 0.0), Eigen::Vector3d(0.8, 2.0, 4.0));
  world.Add(Eigen::Vector3d(-3.0, -2.0, 0.0), Eigen::Vector3d(0.8, -0.4, 4.0));
  const Eigen::Vector3d p(0, 0, 1.5), goal(6, 0, 1.5);
  double d0 = 0.0;
  ASSERT_TRUE(world.Distance(p, &d0));
  PlannerParams P;
  ASSERT_LT(d0, P.d_min_static_m);
  PathPlanner paper(P);
  const PlanResult r = paper.Plan(0.0, Hover(p), goal, world, {});
  ASSERT_TRUE(r.has_path) << Reasons(r);
  // it leaves along the corridor: never closer to a wall while inside D_min
  double prev = d0;
  for (const auto& [t, q] : Samples(r, P.check_dt_s)) {
    double d = 0.0;
    ASSERT_TRUE(world.Distance(q, &d));
    if (d <= P.d_min_static_m) {
      EXPECT_GE(d, prev - 1e-12) << "t " << t;
    }
    prev = d;
  }
  EXPECT_GT(r.candidates[r.chosen].end_W.x(), 0.5);
  // the authors' end-point rule rejects every candidate whose end is still in the corridor
  P.end_point_rule = EndPointRule::kAuthors;
  P.fallback_lengths_m = {0.3};  // only short hops, all ending inside
  P.l_vis_m = 0.6;
  PathPlanner authors(P);
  EXPECT_FALSE(authors.Plan(0.0, Hover(p), goal, world, {}).has_path);
}

TEST(PathPlanner, ADynamicEndPointInsideTheThresholdPassesWhenItGrows) {
  PlannerParams P;
  P.robot_radius_m = 0.0;
  P.covariance_growth_cap_s = 1e-9;  // the current covariance only, so distance alone decides
  BoxWorld world;
  const Eigen::Vector3d p(0, 0, 1.5);
  // a standing person 0.15 m to the right; the primitive drifts away, not out of the threshold
  ObstaclePrediction o = Pedestrian(Eigen::Vector3d(0, -0.45, 0), Eigen::Vector3d::Zero(), 0.0);
  o.P_W = 0.1 * Eigen::Matrix3d::Identity();
  const MotionPrimitive m = Straight(p, p + Eigen::Vector3d(0, 0.05, 0), 2.0);
  double prev = 0.0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.05 * k;
    const double dm = SquaredMahalanobisToCylinder(o, m.Position(t), t, 1e-9);
    ASSERT_GE(dm, prev - 1e-12) << k;  // never closer
    prev = dm;
  }
  ASSERT_LT(prev, P.d_min_dynamic);
  // neither the paper nor the authors' dynamic check has an end-point test
  for (const EndPointRule rule : {EndPointRule::kPaper, EndPointRule::kAuthors}) {
    P.end_point_rule = rule;
    EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, m, world, {o}), kPlanOk) << NameOf(rule);
  }
  // getting closer inside the threshold fails
  const MotionPrimitive in = Straight(p, p + Eigen::Vector3d(0, -0.05, 0), 2.0);
  EXPECT_EQ(PathPlanner(P).CheckPrimitive(0.0, in, world, {o}), kPlanDynamic);
}

}  // namespace
}  // namespace asaa::core
