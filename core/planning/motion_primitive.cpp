#include "core/planning/motion_primitive.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

namespace asaa::core {

namespace {

// per-axis coefficients of jerk(t) = alpha t^2 / 2 + beta t + gamma for each
// fixed/free end combination (Mueller et al., Sec. III and the appendix);
// dp, dv, da are the end errors of the zero-jerk extrapolation.
void SolveAxis(double dp, double dv, double da, double T, bool fp, bool fv, bool fa,
               double* alpha, double* beta, double* gamma) {
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  double a = 0.0, b = 0.0, g = 0.0;
  if (fp && fv && fa) {
    a = (60.0 * T2 * da - 360.0 * T * dv + 720.0 * dp) / T5;
    b = (-24.0 * T3 * da + 168.0 * T2 * dv - 360.0 * T * dp) / T5;
    g = (3.0 * T4 * da - 24.0 * T3 * dv + 60.0 * T2 * dp) / T5;
  } else if (fp && fv) {
    a = (-120.0 * T * dv + 320.0 * dp) / T5;
    b = (72.0 * T2 * dv - 200.0 * T * dp) / T5;
    g = (-12.0 * T3 * dv + 40.0 * T2 * dp) / T5;
  } else if (fp && fa) {
    a = (-15.0 * T2 * da + 90.0 * dp) / (2.0 * T5);
    b = (15.0 * T3 * da - 90.0 * T * dp) / (2.0 * T5);
    g = (-3.0 * T4 * da + 30.0 * T2 * dp) / (2.0 * T5);
  } else if (fv && fa) {
    b = (6.0 * T * da - 12.0 * dv) / T3;
    g = (-2.0 * T2 * da + 6.0 * T * dv) / T3;
  } else if (fp) {
    a = 20.0 * dp / T5;
    b = -20.0 * dp / T4;
    g = 10.0 * dp / T3;
  } else if (fv) {
    b = -3.0 * dv / T3;
    g = 3.0 * dv / T2;
  } else if (fa) {
    g = da / T;
  }
  *alpha = a;
  *beta = b;
  *gamma = g;
}

}  // namespace

MotionPrimitive MotionPrimitive::Solve(const Eigen::Vector3d& p0, const Eigen::Vector3d& v0,
                                       const Eigen::Vector3d& a0, const Eigen::Vector3d& pf,
                                       const Eigen::Vector3d& vf, const Eigen::Vector3d& af,
                                       double duration_s, const EndMask& mask) {
  if (!(duration_s > 0.0) || !std::isfinite(duration_s)) std::abort();  // invariant: T > 0
  MotionPrimitive m;
  m.p0_ = p0;
  m.v0_ = v0;
  m.a0_ = a0;
  m.duration_s_ = duration_s;
  const double T = duration_s;
  for (int i = 0; i < 3; ++i) {
    // end errors of the zero-jerk extrapolation
    const double dp = pf[i] - p0[i] - v0[i] * T - 0.5 * a0[i] * T * T;
    const double dv = vf[i] - v0[i] - a0[i] * T;
    const double da = af[i] - a0[i];
    SolveAxis(dp, dv, da, T, mask.pos[i], mask.vel[i], mask.acc[i], &m.alpha_[i], &m.beta_[i],
              &m.gamma_[i]);
  }
  return m;
}

Eigen::Vector3d MotionPrimitive::Position(double t) const {
  const double t2 = t * t, t3 = t2 * t;
  return alpha_ * (t3 * t2 / 120.0) + beta_ * (t2 * t2 / 24.0) + gamma_ * (t3 / 6.0) +
         a0_ * (0.5 * t2) + v0_ * t + p0_;
}

Eigen::Vector3d MotionPrimitive::Velocity(double t) const {
  const double t2 = t * t;
  return alpha_ * (t2 * t2 / 24.0) + beta_ * (t2 * t / 6.0) + gamma_ * (0.5 * t2) + a0_ * t + v0_;
}

Eigen::Vector3d MotionPrimitive::Acceleration(double t) const {
  const double t2 = t * t;
  return alpha_ * (t2 * t / 6.0) + beta_ * (0.5 * t2) + gamma_ * t + a0_;
}

Eigen::Vector3d MotionPrimitive::Jerk(double t) const {
  return alpha_ * (0.5 * t * t) + beta_ * t + gamma_;
}

double MotionPrimitive::Cost() const {
  // closed-form integral of (alpha t^2/2 + beta t + gamma)^2 over [0, T]
  const double T = duration_s_;
  const double T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  double j = 0.0;
  for (int i = 0; i < 3; ++i) {
    const double a = alpha_[i], b = beta_[i], g = gamma_[i];
    j += a * a * T5 / 20.0 + a * b * T4 / 4.0 + (b * b + a * g) * T3 / 3.0 + b * g * T2 + g * g * T;
  }
  return j;
}

double MotionPrimitive::Thrust(double t) const {
  Eigen::Vector3d f = Acceleration(t);
  f.z() += kGravity;
  return f.norm();
}

void MotionPrimitive::AccelRange(int axis, double t1, double t2, double* a_min,
                                 double* a_max) const {
  auto acc = [&](double t) {
    return alpha_[axis] * t * t * t / 6.0 + beta_[axis] * t * t / 2.0 + gamma_[axis] * t +
           a0_[axis];
  };
  double lo = std::min(acc(t1), acc(t2));
  double hi = std::max(acc(t1), acc(t2));
  // interior extrema: roots of the jerk alpha t^2 / 2 + beta t + gamma
  const double a = alpha_[axis], b = beta_[axis], g = gamma_[axis];
  double roots[2];
  int n = 0;
  if (std::abs(a) > 1e-12) {
    const double disc = b * b - 2.0 * a * g;
    if (disc >= 0.0) {
      const double s = std::sqrt(disc);
      roots[n++] = (-b + s) / a;
      roots[n++] = (-b - s) / a;
    }
  } else if (std::abs(b) > 1e-12) {
    roots[n++] = -g / b;
  }
  for (int k = 0; k < n; ++k) {
    if (roots[k] > t1 && roots[k] < t2) {
      const double v = acc(roots[k]);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
  }
  *a_min = lo;
  *a_max = hi;
}

double MotionPrimitive::MaxJerkSquared(int axis, double t1, double t2) const {
  auto jerk = [&](double t) { return alpha_[axis] * t * t / 2.0 + beta_[axis] * t + gamma_[axis]; };
  double m = std::max(jerk(t1) * jerk(t1), jerk(t2) * jerk(t2));
  if (std::abs(alpha_[axis]) > 1e-12) {
    const double tv = -beta_[axis] / alpha_[axis];  // vertex of the parabola
    if (tv > t1 && tv < t2) m = std::max(m, jerk(tv) * jerk(tv));
  }
  return m;
}

MotionPrimitive::Feasibility MotionPrimitive::CheckInputFeasibility(double f_min_mps2,
                                                                    double f_max_mps2,
                                                                    double w_max_rad_s,
                                                                    double min_dt_s) const {
  return CheckSection(f_min_mps2, f_max_mps2, w_max_rad_s, 0.0, duration_s_, min_dt_s);
}

MotionPrimitive::Feasibility MotionPrimitive::CheckSection(double f_min, double f_max,
                                                           double w_max, double t1, double t2,
                                                           double min_dt) const {
  // the thrust at the section's ends decides infeasibility for certain
  const double f1 = Thrust(t1), f2 = Thrust(t2);
  if (std::max(f1, f2) > f_max || std::min(f1, f2) < f_min) return Feasibility::kInfeasible;
  if (t2 - t1 < min_dt) return Feasibility::kIndeterminable;

  // a box around the thrust vector over the section
  double f_min_sq = 0.0, f_max_sq = 0.0, j_max_sq = 0.0;
  for (int i = 0; i < 3; ++i) {
    double amin = 0.0, amax = 0.0;
    AccelRange(i, t1, t2, &amin, &amax);
    const double g = (i == 2) ? -kGravity : 0.0;
    const double c1 = amin - g, c2 = amax - g;
    // the extremes are attained, and |f| >= |component|
    if (std::max(c1 * c1, c2 * c2) > f_max * f_max) return Feasibility::kInfeasible;
    if (c1 * c2 > 0.0) f_min_sq += std::min(c1 * c1, c2 * c2);
    f_max_sq += std::max(c1 * c1, c2 * c2);
    j_max_sq += MaxJerkSquared(i, t1, t2);
  }
  const double fmin = std::sqrt(f_min_sq), fmax = std::sqrt(f_max_sq);
  // |w_xy| <= |j| / f (Mueller et al., eq. for the body rates)
  const double w_bound =
      fmin > 1e-6 ? std::sqrt(j_max_sq / f_min_sq) : std::numeric_limits<double>::infinity();
  if (fmax < f_min || fmin > f_max) return Feasibility::kInfeasible;
  if (fmin < f_min || fmax > f_max || w_bound > w_max) {
    // undecided: halve the section
    const double th = 0.5 * (t1 + t2);
    const Feasibility r1 = CheckSection(f_min, f_max, w_max, t1, th, min_dt);
    if (r1 != Feasibility::kFeasible) return r1;
    return CheckSection(f_min, f_max, w_max, th, t2, min_dt);
  }
  return Feasibility::kFeasible;
}

}  // namespace asaa::core
