#include "core/planning/path_planner.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include <Eigen/Geometry>
#include <Eigen/LU>

namespace asaa::core {

namespace {

double AngleBetween(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

// per obstacle, per check step k (time k dt): the centre and the inverse covariance
struct DynamicCache {
  double t0_s = 0.0;
  double dt_s = 0.0;
  int steps = 0;                          // k = 0 .. steps - 1
  std::vector<Eigen::Vector3d> centre_W;  // (obstacles x steps)
  std::vector<Eigen::Matrix3d> info_W;    // inverse covariances (obstacles x steps)
};

Eigen::Matrix3d InverseCovariance(const ObstaclePrediction& o, double t_s) {
  Eigen::Matrix3d S = o.CovarianceAt(t_s);
  // guard a singular covariance (zero current covariance at the stamp)
  if (!(S.determinant() > 1e-18)) S += 1e-9 * Eigen::Matrix3d::Identity();
  return S.inverse();
}

// eq:Corrected_delt_p with the height rule, then eq:MDistance
double SquaredMahalanobis(const Eigen::Vector3d& centre_W, const Eigen::Matrix3d& info_W,
                          double radius_m, double height_m, const Eigen::Vector3d& p_W) {
  // closest axis point: the sample's height clamped into the cylinder
  Eigen::Vector3d axis_W = centre_W;
  axis_W.z() = std::clamp(p_W.z(), centre_W.z() - 0.5 * height_m, centre_W.z() + 0.5 * height_m);
  const Eigen::Vector3d diff = p_W - axis_W;
  const double n = diff.norm();
  if (n <= radius_m) return 0.0;
  const Eigen::Vector3d delta = diff * (1.0 - radius_m / n);
  return delta.dot(info_W * delta);
}

// time at which the covariance is taken for absolute time t_s
double CovTime(const PlannerParams& P, double t0_s, double t_s) {
  return P.covariance_growth_cap_s > 0.0 ? std::min(t_s, t0_s + P.covariance_growth_cap_s) : t_s;
}

void BuildCache(const PlannerParams& P, double t0_s, double dt_s, int steps,
                const std::vector<ObstaclePrediction>& obs, DynamicCache* c) {
  c->t0_s = t0_s;
  c->dt_s = dt_s;
  c->steps = steps;
  c->centre_W.resize(obs.size() * static_cast<size_t>(steps));
  c->info_W.resize(obs.size() * static_cast<size_t>(steps));
  for (size_t j = 0; j < obs.size(); ++j) {
    for (int k = 0; k < steps; ++k) {
      const double t = t0_s + k * dt_s;
      const size_t idx = j * static_cast<size_t>(steps) + static_cast<size_t>(k);
      c->centre_W[idx] = obs[j].CentreAt(t);
      c->info_W[idx] = InverseCovariance(obs[j], CovTime(P, t0_s, t));
    }
  }
}

int NumSteps(double T, double dt) {
  return std::max(1, static_cast<int>(std::ceil(T / dt - 1e-9)));
}

}  // namespace

double SquaredMahalanobisToCylinder(const ObstaclePrediction& o, const Eigen::Vector3d& p_W,
                                    double t_s, double cov_t_s) {
  const double tc = std::isnan(cov_t_s) ? t_s : cov_t_s;
  return SquaredMahalanobis(o.CentreAt(t_s), InverseCovariance(o, tc), o.radius_m, o.height_m,
                            p_W);
}

PathPlanner::PathPlanner(const PlannerParams& params) : params_(params) {
  if (params_.z_min_m >= params_.z_max_m)
    throw std::invalid_argument("planner: z_min_m must be below z_max_m");
  if (params_.f_min_mps2 >= params_.f_max_mps2)
    throw std::invalid_argument("planner: f_min_mps2 must be below f_max_mps2");
  if (params_.num_yaw_samples < 1)
    throw std::invalid_argument("planner: num_yaw_samples must be at least 1");
  if (params_.elevation_offsets_m.empty())
    throw std::invalid_argument("planner: elevation_offsets_m must not be empty");
}

namespace {

// the checks of one primitive; the dynamic terms come from the cache where
// the sample time is on its grid
int CheckWithCache(const PlannerParams& P, const MotionPrimitive& m, const StaticDistance& map,
                   const std::vector<ObstaclePrediction>& obstacles, const DynamicCache& cache,
                   std::vector<Eigen::Vector3d>* samples) {
  const double T = m.Duration();
  const int K = NumSteps(T, P.check_dt_s);
  // samples k = 0 (the start) .. K (the end, at T)
  samples->resize(static_cast<size_t>(K) + 1);
  for (int k = 0; k <= K; ++k) (*samples)[k] = m.Position(std::min(k * P.check_dt_s, T));
  const std::vector<Eigen::Vector3d>& s = *samples;

  // altitude band; a sample outside may not move further out
  for (int k = 1; k <= K; ++k) {
    const double z = s[k].z(), zp = s[k - 1].z();
    if (z < P.z_min_m && z < zp) return kPlanAltitude;
    if (z > P.z_max_m && z > zp) return kPlanAltitude;
  }

  // inputs (Mueller's recursive test); undecided counts as infeasible
  if (P.check_feasibility &&
      m.CheckInputFeasibility(P.f_min_mps2, P.f_max_mps2, P.w_max_rad_s,
                              P.feasibility_min_dt_s) != MotionPrimitive::Feasibility::kFeasible)
    return kPlanInfeasible;

  // static obstacles, eq:collision free_discrete; outside the map is unsafe;
  // with the authors' end-point rule the end must be clear of D_min as well
  const bool end_clear = P.end_point_rule == EndPointRule::kAuthors;
  double d_prev = 0.0;
  for (int k = 0; k <= K; ++k) {
    double d = 0.0;
    if (!map.Distance(s[k], &d)) return kPlanOutsideMap;
    if (end_clear && k == K && !(d > P.d_min_static_m)) return kPlanStatic;
    if (k > 0 && !(d > P.d_min_static_m || d >= d_prev)) return kPlanStatic;
    d_prev = d;
  }

  // never-seen space is not free, but for the robot's own volume
  if (P.unknown_space == UnknownSpace::kReject) {
    const Eigen::Vector3d half = 0.5 * P.self_box_m;
    for (int k = 1; k <= K; ++k) {
      if (((s[k] - s[0]).cwiseAbs().array() <= half.array()).all()) continue;
      if (!map.ObservedFree(s[k])) return kPlanUnseen;
    }
  }

  // every dynamic obstacle, eq:MDistance with eq:collision free_discrete
  for (size_t j = 0; j < obstacles.size(); ++j) {
    const ObstaclePrediction& o = obstacles[j];
    double dm_prev = 0.0;
    for (int k = 0; k <= K; ++k) {
      const double t_rel = std::min(k * P.check_dt_s, T);
      double dm = 0.0;
      if (k < cache.steps && t_rel == k * P.check_dt_s) {
        const size_t idx = j * static_cast<size_t>(cache.steps) + static_cast<size_t>(k);
        dm = SquaredMahalanobis(cache.centre_W[idx], cache.info_W[idx], o.radius_m, o.height_m,
                                s[k]);
      } else {
        dm = SquaredMahalanobisToCylinder(o, s[k], cache.t0_s + t_rel,
                                          CovTime(P, cache.t0_s, cache.t0_s + t_rel));
      }
      if (k > 0 && !(dm > P.d_min_dynamic || dm >= dm_prev)) return kPlanDynamic;
      dm_prev = dm;
    }
  }
  return kPlanOk;
}

}  // namespace

int PathPlanner::CheckPrimitive(double t0_s, const MotionPrimitive& m, const StaticDistance& map,
                                const std::vector<ObstaclePrediction>& obstacles) const {
  DynamicCache cache;
  BuildCache(params_, t0_s, params_.check_dt_s,
             NumSteps(m.Duration(), params_.check_dt_s) + 1, obstacles, &cache);
  std::vector<Eigen::Vector3d> samples;
  return CheckWithCache(params_, m, map, obstacles, cache, &samples);
}

PlanResult PathPlanner::Plan(double t_s, const PlannerState& s, const Eigen::Vector3d& goal_W,
                             const StaticDistance& map,
                             const std::vector<ObstaclePrediction>& obstacles_in) {
  const PlannerParams& P = params_;
  PlanResult result;
  // each cylinder grown by the robot's radius, so the check is robot body to person
  std::vector<ObstaclePrediction> obstacles = obstacles_in;
  for (ObstaclePrediction& o : obstacles) o.radius_m += P.robot_radius_m;
  result.t0_s = t_s;

  // goal direction l1 (eq:smaple region2); undefined at the goal: keep the last one
  const Eigen::Vector3d l1 = goal_W - s.p_W;
  const double d_goal = l1.norm();
  result.goal_reached = d_goal <= P.goal_tolerance_m;
  Eigen::Vector3d u1 = Eigen::Vector3d::UnitX();
  if (d_goal > 1e-9) {
    u1 = l1 / d_goal;
  } else if (last_dir_W_) {
    u1 = *last_dir_W_;
  }

  // candidates: yaw offsets in [-theta_val, theta_val] about the goal bearing,
  // times the elevation offsets, at distance l_vis (the direct one stops at the goal)
  const int ny = P.num_yaw_samples;
  const int ne = static_cast<int>(P.elevation_offsets_m.size());
  struct Raw {
    Eigen::Vector3d l2;
    double yaw;
    double cost;
    double angle;
    int group;  // 0: the l_vis rings; k > 0: fallback ring k, tried after group k - 1
  };
  std::vector<Raw> raw;
  raw.reserve(static_cast<size_t>((2 + P.fallback_lengths_m.size()) * ny * ne));
  // one ring of candidates at distance `ring` (the direct one stops at the goal)
  auto add_ring = [&](double ring, int group) {
    for (int e = 0; e < ne; ++e) {
      const double dz = P.elevation_offsets_m[e];
      for (int i = 0; i < ny; ++i) {
        const double yaw = ny == 1 ? 0.0 : -P.theta_val_rad + 2.0 * P.theta_val_rad * i / (ny - 1);
        const Eigen::Vector3d u = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()) * u1;
        const bool direct = std::abs(yaw) < 1e-12 && dz == 0.0;
        if (direct && group == 0 && ring < P.l_vis_m) continue;  // the outer ring's direct one ends at the goal
        const double len = direct ? std::min(d_goal, ring) : ring;
        Eigen::Vector3d l2 = len * u + Eigen::Vector3d(0.0, 0.0, dz);
        const double n = l2.norm();
        if (n > ring) l2 *= ring / n;  // |l2| <= ring <= l_vis
        if (l2.norm() < 1e-9) l2 = 1e-9 * u;
        Raw r;
        r.l2 = l2;
        r.yaw = yaw;
        r.angle = AngleBetween(u1, l2);
        r.group = group;
        // no change cost once at the goal: an overshoot must be able to turn back
        const double change =
            (last_dir_W_ && !result.goal_reached) ? AngleBetween(*last_dir_W_, l2) : 0.0;
        r.cost = P.k_goal * r.angle * r.angle + P.k_change * change * change;
        raw.push_back(r);
      }
    }
  };
  // near the goal a second ring at the goal's distance, tried first at equal
  // cost, so that the robot can end beside a goal it cannot end exactly at
  if (d_goal < P.l_vis_m && d_goal > P.goal_tolerance_m) add_ring(d_goal, 0);
  add_ring(P.l_vis_m, 0);
  for (size_t k = 0; k < P.fallback_lengths_m.size(); ++k)
    add_ring(std::min(P.fallback_lengths_m[k], P.l_vis_m), static_cast<int>(k) + 1);
  std::vector<int> order(raw.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return raw[a].group != raw[b].group ? raw[a].group < raw[b].group : raw[a].cost < raw[b].cost;
  });

  // dynamic terms on the time grid, for the longest primitive possible
  const double v_avg_min = 0.5 * P.speed_mps;
  const double t_max = P.LongestPrimitiveS();
  DynamicCache cache;
  BuildCache(P, t_s, P.check_dt_s, NumSteps(t_max, P.check_dt_s) + 1, obstacles, &cache);

  result.candidates.reserve(raw.size());
  for (int idx : order) {
    const Raw& r = raw[idx];
    PlanCandidate c;
    c.end_W = s.p_W + r.l2;
    c.cost = r.cost;
    c.yaw_offset_rad = r.yaw;
    c.angle_to_goal_rad = r.angle;
    c.fallback = r.group > 0;
    result.candidates.push_back(c);
  }
  if (!result.candidates.empty() && !std::isfinite(s.p_W.sum() + s.v_W.sum() + s.a_W.sum()))
    return result;  // non-finite state: no path

  for (size_t ci = 0; ci < result.candidates.size(); ++ci) {
    PlanCandidate& c = result.candidates[ci];
    const Eigen::Vector3d l2 = c.end_W - s.p_W;
    const double len = l2.norm();
    const Eigen::Vector3d d = l2 / len;
    // end velocity: cruise speed, slowing down to stop at the goal within l_vis
    const Eigen::Vector3d to_goal = goal_W - c.end_W;
    const double speed = P.speed_mps * std::min(1.0, to_goal.norm() / P.l_vis_m);
    Eigen::Vector3d vf = Eigen::Vector3d::Zero();
    if (speed > 1e-9 && !c.fallback)
      vf = speed * (P.end_velocity_toward_goal ? to_goal.normalized() : d);
    // duration from the mean of the start and end speeds along the candidate
    const double v_avg = std::max(0.5 * (std::max(s.v_W.dot(d), 0.0) + vf.norm()), v_avg_min);
    const double T = std::max(len / v_avg, P.min_duration_s);
    const MotionPrimitive m = MotionPrimitive::Solve(s.p_W, s.v_W, s.a_W, c.end_W, vf,
                                                     Eigen::Vector3d::Zero(), T);
    c.checked = true;
    c.reason = CheckWithCache(P, m, map, obstacles, cache, &samples_);
    c.safe = c.reason == kPlanOk;
    if (c.safe) {
      result.has_path = true;
      result.primitive = m;
      result.chosen = static_cast<int>(ci);
      last_dir_W_ = d;
      break;
    }
  }
  return result;
}

}  // namespace asaa::core
