#include "core/gaze/gaze_planner.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace asaa::core {

GazePlanner::~GazePlanner() = default;

double GazePenalty(double theta_rad, double hfov_rad) {
  // eq:Gx
  const double half = 0.5 * hfov_rad;
  if (std::abs(theta_rad) <= half) return 0.0;
  return theta_rad * theta_rad - half * half;
}

GazeForms EffectiveGazeForms(const GazeParams& p) {
  const bool authors = p.cost_form == GazeForm::kAuthors;
  const GazeForm form = p.cost_form;
  GazeForms f;
  f.f1_chosen_primitive = p.f1_target.value_or(authors ? F1Target::kChosenPrimitive : F1Target::kGoal) ==
                          F1Target::kChosenPrimitive;
  f.f2_authors = p.f2_form.value_or(form) == GazeForm::kAuthors;
  f.f3_authors = p.f3_form.value_or(form) == GazeForm::kAuthors;
  return f;
}

void ResolveCostForm(GazeParams* gaze, SudParams* sud) {
  const GazeForms f = EffectiveGazeForms(*gaze);
  gaze->f1_target = f.f1_chosen_primitive ? F1Target::kChosenPrimitive : F1Target::kGoal;
  gaze->f2_form = f.f2_authors ? GazeForm::kAuthors : GazeForm::kPaper;
  gaze->f3_form = f.f3_authors ? GazeForm::kAuthors : GazeForm::kPaper;
  sud->hit_rule = EffectiveHitRule(*sud, gaze->cost_form);
  sud->miss_form = EffectiveMissForm(*sud, gaze->cost_form);
}

namespace {

bool IsLimited(const GazeInput& in) { return in.coordinate == GazeCoordinate::kHinge; }

void CheckResolution(const GazeParams& p) {
  if (!(p.resolution_rad > 0.0) || p.resolution_rad > kPi)
    throw std::invalid_argument("gaze.resolution_rad must be in (0, pi]");
}

// world yaw of a candidate given in the planner's coordinate
double ToWorld(const GazeInput& in, double xi) {
  return IsLimited(in) ? in.reference_yaw_rad + xi : xi;
}

// xi_{t-1} in the coordinate f5 is computed in: the hinge angle as is (limited),
// the world yaw unwrapped next to xi_0 (free, where 2 pi apart is the same pose)
double LastForF5(const GazeInput& in) {
  if (IsLimited(in)) return in.last_planned_rad;
  return in.current_rad + AngleDiff(in.last_planned_rad, in.current_rad);
}

// the parts of eq:Fx that do not depend on the candidate
struct Prepared {
  GazeForms forms;
  double w1 = 0.0;  // lambda1 (1 - U(target)), or 0 without goal (or path)
  double d_g = 0.0; // f1's target: d_g, or the chosen primitive's direction
  double w2 = 0.0;  // lambda2 v_h^2 (1 - U(d_v)), or the authors' speed scale for v_h^2
  double d_v = 0.0;
  std::vector<double> w3;  // lambda3 beta |v_o| / |p_o| per obstacle (paper f3)
  std::vector<double> d_o;
  double k3 = 0.0;  // lambda3 (authors' f3)
  double last = 0.0;
};

// the authors' f3 reach: obstacles within this many steps of the axis
constexpr double kAuthorsF3Steps = 3.0;
// the authors' f2 is off at or below this horizontal speed component (m/s)
constexpr double kAuthorsF2MinSpeed = 0.05;

// fills q, reusing its vectors' capacity
void Prepare(const GazeParams& p, const GazeInput& in, Prepared* out) {
  if (in.sud == nullptr) throw std::invalid_argument("multi_objective gaze planner needs GazeInput::sud");
  Prepared& q = *out;
  q.w1 = q.d_g = q.w2 = q.d_v = 0.0;
  q.w3.clear();
  q.d_o.clear();
  if (q.forms.f1_chosen_primitive) {
    if (in.has_goal && in.has_path) {
      q.d_g = in.chosen_dir_W;
      q.w1 = p.lambda1 * (1.0 - in.sud->U(q.d_g));  // the authors' planned-direction term
    }
  } else if (in.has_goal) {
    q.d_g = in.goal_dir_W;
    q.w1 = p.lambda1 * (1.0 - in.sud->U(q.d_g));  // eq:f1
  }
  if (q.forms.f2_authors) {
    const double s = in.v_W.cwiseAbs().maxCoeff();
    if (s > kAuthorsF2MinSpeed && in.v_max_mps > 0.0) {
      q.d_v = std::atan2(in.v_W.y(), in.v_W.x());
      q.w2 = p.lambda2 * std::min(1.0, s / in.v_max_mps) * (1.0 - in.sud->U(q.d_v));  // the authors' velocity term
    }
  } else {
    const double vh2 = in.v_W.squaredNorm();
    if (vh2 > 0.0) {
      q.d_v = std::atan2(in.v_W.y(), in.v_W.x());
      q.w2 = p.lambda2 * vh2 * (1.0 - in.sud->U(q.d_v));  // eq:f2
    }
  }
  q.w3.reserve(in.obstacles.size());
  q.d_o.reserve(in.obstacles.size());
  q.k3 = p.lambda3;
  for (const auto& o : in.obstacles) {
    if (!q.forms.f3_authors) {
      const double dist = std::max(o.p_rel_W.norm(), 1e-3);  // guard: obstacle at the robot
      q.w3.push_back(p.lambda3 * p.beta * o.v_rel_W.norm() / dist);  // eq:f3
    }
    q.d_o.push_back(std::atan2(o.p_rel_W.y(), o.p_rel_W.x()));
  }
  q.last = LastForF5(in);
}

// the authors' f3 at world yaw `yaw`: a triangular bonus per obstacle near
// its bearing, the sum floored at -2 k (k = lambda3, or 1 unweighted)
double AuthorsF3(const Prepared& q, double k, double yaw, double delta) {
  double c = 0.0;
  for (const double d_o : q.d_o) {
    const double off = std::abs(AngleDiff(d_o, yaw));
    if (off <= kAuthorsF3Steps * delta) c -= k / kAuthorsF3Steps * (kAuthorsF3Steps - off / delta);
  }
  return std::max(c, -2.0 * k);
}

// f1's and f2's angle penalty: G (paper) or the squared wrapped angle (authors)
double Penalty(bool authors, double a, double hfov_rad) { return authors ? a * a : GazePenalty(a, hfov_rad); }

double Cost(const GazeParams& p, bool limited, const GazeInput& in, const Prepared& q, double xi) {
  const double yaw = limited ? in.reference_yaw_rad + xi : xi;  // ToWorld
  const double h = in.hfov_rad;
  double c = 0.0;
  // G's argument is wrapped to [-pi, pi]
  if (q.w1 != 0.0) c += q.w1 * Penalty(q.forms.f1_chosen_primitive, AngleDiff(yaw, q.d_g), h);
  if (q.w2 != 0.0) c += q.w2 * Penalty(q.forms.f2_authors, AngleDiff(yaw, q.d_v), h);
  if (q.forms.f3_authors) {
    if (q.k3 != 0.0 && !q.d_o.empty()) c += AuthorsF3(q, q.k3, yaw, p.resolution_rad);
  } else {
    for (std::size_t j = 0; j < q.w3.size(); ++j)
      c += q.w3[j] * GazePenalty(AngleDiff(yaw, q.d_o[j]), h);
  }
  c += p.lambda4 * in.sud->U(yaw);  // eq:f4
  const double dxi = xi - q.last;    // eq:f5, on the unwrapped coordinate
  c += p.lambda5 * dxi * dxi;
  return c;
}

class MultiObjectivePlanner final : public GazePlanner {
 public:
  explicit MultiObjectivePlanner(const GazeParams& p) : p_(p) {
    CheckResolution(p_);
    q_.forms = EffectiveGazeForms(p_);
  }
  GazeResult Plan(const GazeInput& in) override {
    Prepare(p_, in, &q_);
    const Prepared& q = q_;
    GazeResult best;
    best.cost = std::numeric_limits<double>::infinity();
    // enumeration over S in ascending order; the first minimum wins
    const bool limited = IsLimited(in);
    ForEachCandidate(limited, in.current_rad, [&](double xi) {
      const double c = Cost(p_, limited, in, q, xi);
      if (c < best.cost) {
        best.cost = c;
        best.angle_rad = xi;
      }
    });
    best.yaw_W = WrapPi(ToWorld(in, best.angle_rad));
    return best;
  }
  std::string Name() const override { return "multi_objective"; }

  template <typename F>
  void ForEachCandidate(bool limited, double current_rad, F&& f) const {
    const double d = p_.resolution_rad;
    if (limited) {
      // S = {-pi-delta, -pi, ..., pi+delta}
      const int n = static_cast<int>(std::floor((2.0 * kPi + 2.0 * d) / d + 1e-9)) + 1;
      for (int k = 0; k < n; ++k) f(-kPi - d + k * d);
    } else {
      // S = {xi0-pi, xi0-pi+delta, ..., xi0+pi-delta}
      const int n = std::max(1, static_cast<int>(std::lround(2.0 * kPi / d)));
      const double step = 2.0 * kPi / n;
      for (int k = 0; k < n; ++k) f(current_rad - kPi + k * step);
    }
  }

 private:
  GazeParams p_;
  Prepared q_;  // scratch, reused between calls
};

class VelocityPlanner final : public GazePlanner {
 public:
  explicit VelocityPlanner(const GazeParams& p) : p_(p) { CheckResolution(p_); }
  GazeResult Plan(const GazeInput& in) override {
    GazeResult r;
    const double d = p_.resolution_rad;
    const bool hovering = in.v_planned_W.norm() < p_.hover_speed_mps;
    if (hovering && !in.has_goal) {
      // hovering without a goal: hold the last target
      r.angle_rad = LastForF5(in);
    } else {
      // the planned flight direction; hovering: the direction it is to fly, the goal's
      const double d_v = hovering ? in.goal_dir_W : std::atan2(in.v_planned_W.y(), in.v_planned_W.x());
      if (IsLimited(in)) {
        // the admissible hinge angle (within [-pi-delta, pi+delta]) nearest the current one
        const double h = WrapPi(d_v - in.reference_yaw_rad);
        double best = h;
        double best_dist = std::numeric_limits<double>::infinity();
        for (int k = -1; k <= 1; ++k) {
          const double c = h + 2.0 * kPi * k;
          if (c < -kPi - d - 1e-12 || c > kPi + d + 1e-12) continue;
          const double dist = std::abs(c - in.current_rad);
          if (dist < best_dist) {
            best_dist = dist;
            best = c;
          }
        }
        r.angle_rad = best;
      } else {
        r.angle_rad = in.current_rad + AngleDiff(d_v, in.current_rad);
      }
    }
    r.yaw_W = WrapPi(ToWorld(in, r.angle_rad));
    r.cost = 0.0;
    return r;
  }
  std::string Name() const override { return "velocity"; }

 private:
  GazeParams p_;
};

}  // namespace

std::vector<double> GazeCandidates(const GazeParams& p, GazeCoordinate coordinate, double current_rad) {
  MultiObjectivePlanner planner(p);
  std::vector<double> out;
  planner.ForEachCandidate(coordinate == GazeCoordinate::kHinge, current_rad,
                           [&](double xi) { out.push_back(xi); });
  return out;
}

GazeCostTerms GazeCosts(const GazeParams& p, const GazeInput& in, double xi) {
  GazeParams unit = p;
  unit.lambda1 = unit.lambda2 = unit.lambda3 = unit.lambda4 = unit.lambda5 = 1.0;
  Prepared q;
  q.forms = EffectiveGazeForms(p);
  Prepare(unit, in, &q);
  const double yaw = ToWorld(in, xi);
  GazeCostTerms t;
  t.f1 = q.w1 * Penalty(q.forms.f1_chosen_primitive, AngleDiff(yaw, q.d_g), in.hfov_rad);
  t.f2 = q.w2 * Penalty(q.forms.f2_authors, AngleDiff(yaw, q.d_v), in.hfov_rad);
  if (q.forms.f3_authors) {
    t.f3 = q.d_o.empty() ? 0.0 : AuthorsF3(q, 1.0, yaw, p.resolution_rad);
  } else {
    for (std::size_t j = 0; j < q.w3.size(); ++j)
      t.f3 += q.w3[j] * GazePenalty(AngleDiff(yaw, q.d_o[j]), in.hfov_rad);
  }
  t.f4 = in.sud->U(yaw);
  t.f5 = (xi - q.last) * (xi - q.last);
  return t;
}

std::unique_ptr<GazePlanner> MakeGazePlanner(const std::string& name, const GazeParams& params) {
  if (name == "multi_objective") return std::make_unique<MultiObjectivePlanner>(params);
  if (name == "velocity") return std::make_unique<VelocityPlanner>(params);
  throw std::invalid_argument("unknown gaze planner \"" + name +
                              "\"; valid names: multi_objective, velocity");
}

}  // namespace asaa::core
