#include "core/planning/motion_primitive.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

using Feas = MotionPrimitive::Feasibility;

Eigen::Vector3d RandVec(std::mt19937_64* rng, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  return Eigen::Vector3d(u(*rng), u(*rng), u(*rng));
}

void ExpectNear3(const Eigen::Vector3d& a, const Eigen::Vector3d& b, double tol) {
  for (int i = 0; i < 3; ++i) EXPECT_NEAR(a[i], b[i], tol) << "axis " << i;
}

TEST(MotionPrimitive, FixedEndsMetToTolerance) {
  std::mt19937_64 rng(1);
  std::uniform_real_distribution<double> ut(0.3, 3.0);
  for (int n = 0; n < 500; ++n) {
    const Eigen::Vector3d p0 = RandVec(&rng, -5, 5), v0 = RandVec(&rng, -3, 3),
                          a0 = RandVec(&rng, -4, 4), pf = RandVec(&rng, -5, 5),
                          vf = RandVec(&rng, -3, 3), af = RandVec(&rng, -4, 4);
    const double T = ut(rng);
    const MotionPrimitive m = MotionPrimitive::Solve(p0, v0, a0, pf, vf, af, T);
    ExpectNear3(m.Position(0.0), p0, 1e-9);
    ExpectNear3(m.Velocity(0.0), v0, 1e-9);
    ExpectNear3(m.Acceleration(0.0), a0, 1e-9);
    ExpectNear3(m.Position(T), pf, 1e-9);
    ExpectNear3(m.Velocity(T), vf, 1e-9);
    ExpectNear3(m.Acceleration(T), af, 1e-9);
    EXPECT_DOUBLE_EQ(m.Duration(), T);
  }
}

// every fixed/free combination: the fixed ends are met and the free ones
// satisfy the optimality (transversality) conditions of Mueller et al.:
// free position -> alpha = 0, free velocity -> alpha T + beta = 0,
// free acceleration -> jerk(T) = 0
TEST(MotionPrimitive, FreeEndsMeetFixedOnesAndAreOptimal) {
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ut(0.3, 3.0);
  for (int n = 0; n < 400; ++n) {
    const int combo = n % 8;
    MotionPrimitive::EndMask mask;
    for (int i = 0; i < 3; ++i) {
      const int c = (combo + i) % 8;  // a different combination per axis
      mask.pos[i] = c & 1;
      mask.vel[i] = c & 2;
      mask.acc[i] = c & 4;
    }
    const Eigen::Vector3d p0 = RandVec(&rng, -5, 5), v0 = RandVec(&rng, -3, 3),
                          a0 = RandVec(&rng, -4, 4), pf = RandVec(&rng, -5, 5),
                          vf = RandVec(&rng, -3, 3), af = RandVec(&rng, -4, 4);
    const double T = ut(rng);
    const MotionPrimitive m = MotionPrimitive::Solve(p0, v0, a0, pf, vf, af, T, mask);
    ExpectNear3(m.Position(0.0), p0, 1e-9);
    ExpectNear3(m.Velocity(0.0), v0, 1e-9);
    ExpectNear3(m.Acceleration(0.0), a0, 1e-9);
    for (int i = 0; i < 3; ++i) {
      const double scale = 1.0 + std::abs(m.alpha()[i]) * T * T + std::abs(m.beta()[i]) * T;
      if (mask.pos[i]) EXPECT_NEAR(m.Position(T)[i], pf[i], 1e-9);
      else EXPECT_NEAR(m.alpha()[i], 0.0, 1e-12 * scale);
      if (mask.vel[i]) EXPECT_NEAR(m.Velocity(T)[i], vf[i], 1e-9);
      else EXPECT_NEAR(m.alpha()[i] * T + m.beta()[i], 0.0, 1e-9 * scale);
      if (mask.acc[i]) EXPECT_NEAR(m.Acceleration(T)[i], af[i], 1e-9);
      else EXPECT_NEAR(m.Jerk(T)[i], 0.0, 1e-9 * scale);
    }
    // fixing the free components at any other value costs at least as much,
    // and at the optimum's own end values exactly as much
    const Eigen::Vector3d pe = m.Position(T), ve = m.Velocity(T), ae = m.Acceleration(T);
    Eigen::Vector3d pp = pf, vv = vf, aa = af, pq = pf, vq = vf, aq = af;
    for (int i = 0; i < 3; ++i) {
      if (!mask.pos[i]) { pp[i] = pe[i]; pq[i] = pe[i] + 0.3; }
      if (!mask.vel[i]) { vv[i] = ve[i]; vq[i] = ve[i] - 0.2; }
      if (!mask.acc[i]) { aa[i] = ae[i]; aq[i] = ae[i] + 0.5; }
    }
    const MotionPrimitive same = MotionPrimitive::Solve(p0, v0, a0, pp, vv, aa, T);
    const MotionPrimitive other = MotionPrimitive::Solve(p0, v0, a0, pq, vq, aq, T);
    EXPECT_NEAR(same.Cost(), m.Cost(), 1e-7 * (1.0 + m.Cost()));
    EXPECT_GE(other.Cost(), m.Cost() * (1.0 - 1e-9));
  }
}

TEST(MotionPrimitive, CostEqualsIntegratedSquaredJerk) {
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> ut(0.3, 3.0);
  for (int n = 0; n < 100; ++n) {
    MotionPrimitive::EndMask mask;
    mask.acc = {n % 2 == 0, true, n % 3 == 0};
    const MotionPrimitive m = MotionPrimitive::Solve(
        RandVec(&rng, -5, 5), RandVec(&rng, -3, 3), RandVec(&rng, -4, 4), RandVec(&rng, -5, 5),
        RandVec(&rng, -3, 3), RandVec(&rng, -4, 4), ut(rng), mask);
    // composite Simpson over 4000 intervals
    const int N = 4000;
    const double T = m.Duration(), h = T / N;
    double s = 0.0;
    for (int k = 0; k <= N; ++k) {
      const double w = (k == 0 || k == N) ? 1.0 : (k % 2 ? 4.0 : 2.0);
      s += w * m.Jerk(k * h).squaredNorm();
    }
    s *= h / 3.0;
    EXPECT_NEAR(m.Cost(), s, 1e-9 * (1.0 + s));
  }
}

TEST(MotionPrimitive, RestToRestIsSymmetric) {
  const MotionPrimitive m = MotionPrimitive::Solve(
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d(1.5, 0, 0), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 2.0);
  EXPECT_NEAR(m.Position(1.0).x(), 0.75, 1e-12);
  EXPECT_NEAR(m.Velocity(1.0).x(), 1.875 * 1.5 / 2.0, 1e-12);  // min-jerk peak speed
}

// dense sampling of thrust and roll/pitch rate: |w_xy| = |j - (j.n) n| / |f|
bool DenseViolation(const MotionPrimitive& m, double f_min, double f_max, double w_max,
                    double margin, bool thrust_only) {
  const int N = 3000;
  for (int k = 0; k <= N; ++k) {
    const double t = m.Duration() * k / N;
    Eigen::Vector3d f = m.Acceleration(t);
    f.z() += MotionPrimitive::kGravity;
    const double fn = f.norm();
    if (fn < f_min - margin || fn > f_max + margin) return true;
    if (thrust_only) continue;
    const Eigen::Vector3d n = f / fn;
    const Eigen::Vector3d j = m.Jerk(t);
    const double w = (j - j.dot(n) * n).norm() / fn;
    if (w > w_max + margin) return true;
  }
  return false;
}

TEST(MotionPrimitive, FeasibilityNeverFeasibleWhenSamplingFindsAViolation) {
  std::mt19937_64 rng(4);
  std::uniform_real_distribution<double> ut(0.4, 3.0);
  const double f_min = 5.0, f_max = 15.0, w_max = 3.0;
  int feasible = 0, infeasible = 0, undecided = 0, violating = 0;
  for (int n = 0; n < 1000; ++n) {
    const MotionPrimitive m = MotionPrimitive::Solve(
        Eigen::Vector3d::Zero(), RandVec(&rng, -2, 2), RandVec(&rng, -3, 3),
        RandVec(&rng, -3, 3), RandVec(&rng, -2, 2), Eigen::Vector3d::Zero(), ut(rng));
    const Feas r = m.CheckInputFeasibility(f_min, f_max, w_max, 0.02);
    const bool viol = DenseViolation(m, f_min, f_max, w_max, 0.0, false);
    violating += viol;
    if (r == Feas::kFeasible) {
      ++feasible;
      EXPECT_FALSE(viol) << "primitive " << n << " judged feasible but violates";
    } else if (r == Feas::kInfeasible) {
      ++infeasible;
      // infeasible is only claimed for a real thrust violation
      EXPECT_TRUE(DenseViolation(m, f_min, f_max, w_max, -1e-3, true)) << "primitive " << n;
    } else {
      ++undecided;
    }
  }
  // the sample has all kinds
  EXPECT_GT(feasible, 100);
  EXPECT_GT(infeasible, 100);
  EXPECT_GT(violating, 100);
}

TEST(MotionPrimitive, HoverIsFeasible) {
  const MotionPrimitive m = MotionPrimitive::Solve(
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(),
      Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero(), 1.0);
  EXPECT_EQ(m.CheckInputFeasibility(2.0, 15.0, 6.0, 0.02), Feas::kFeasible);
  EXPECT_EQ(m.CheckInputFeasibility(10.0, 15.0, 6.0, 0.02), Feas::kInfeasible);
  EXPECT_DOUBLE_EQ(m.Cost(), 0.0);
}

}  // namespace
}  // namespace asaa::core
