#pragma once
// Gaze planners (paper Sec. III-B): where the camera should look next.
// The planner returns a target angle; the rate limit (1.2 rad/s) belongs to
// whatever realises it (servo or body yaw), not to the planner.

#include <array>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/units.hpp"
#include "core/serialize.hpp"
#include "core/gaze/sud.hpp"

namespace asaa::core {

/// f1's target (GazeParams::f1_target).
enum class F1Target { kGoal, kChosenPrimitive };
constexpr std::array<const char*, 2> EnumNames(F1Target) { return {"goal", "chosen_primitive"}; }

struct GazeParams {
  double lambda1 = 0.2;  // weight of f1, goal direction (-)
  double lambda2 = 0.9;  // weight of f2, flight direction (s^2/m^2)
  double lambda3 = 1.0;  // weight of f3, dynamic obstacles (-)
  double lambda4 = 0.1;  // weight of f4, sense update degree (-)
  double lambda5 = 0.4;  // weight of f5, change from the last plan (1/rad^2)
  double beta = 1.0;     // weight of |v_o| against |p_o| in f3 (s)
  double resolution_rad = kPi / 8.0;  // delta, enumeration step (rad)
  // below this planned speed the velocity planner looks along the goal
  // direction (the paper's hover: f1 on the goal), without a goal it holds (m/s)
  double hover_speed_mps = 0.2;
  // the set of forms below and sud.hit_rule / sud.miss_form: "paper" as
  // printed (eq:f1..eq:f3, eq:hit, eq:L), "authors" as the authors' code
  // (local_planning_dynamic.cpp); a per-term key that is set overrides it
  GazeForm cost_form = GazeForm::kPaper;
  // f1's target: "goal" d_g with G (eq:f1); "chosen_primitive" the chosen
  // primitive's direction, (1 - U) x the squared angle, zero without a path
  // (the authors' theta_h_chosen). null: cost_form's
  std::optional<F1Target> f1_target;
  // f2: "paper" lambda2 v_h^2 (1 - U(d_v)) G (eq:f2); "authors" lambda2 x
  // min(1, max(|v_x|, |v_y|) / v_max) x (1 - U(d_v)) x the squared angle, zero
  // at or below 0.05 m/s (v_max: planner.speed_mps). null: cost_form's
  std::optional<GazeForm> f2_form;
  // f3: "paper" lambda3 beta |v_o| / |p_o| G per obstacle (eq:f3); "authors"
  // -lambda3 / 3 x (3 - |angle| / delta) per obstacle within 3 delta of its
  // bearing, the sum floored at -2 lambda3. null: cost_form's
  std::optional<GazeForm> f3_form;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("lambda1", &lambda1, Check().NonNegative());
    a->Visit("lambda2", &lambda2, Check().NonNegative());
    a->Visit("lambda3", &lambda3, Check().NonNegative());
    a->Visit("lambda4", &lambda4, Check().NonNegative());
    a->Visit("lambda5", &lambda5, Check().NonNegative());
    a->Visit("beta", &beta, Check().NonNegative());
    a->Visit("resolution_rad", &resolution_rad, Check().Above(0.0).AtMost(kPi));
    a->Limit("resolution_rad", std::round(2.0 * kPi / resolution_rad), 720.0,
             "gaze directions (2 pi / resolution_rad; 0.5 deg at the finest)");
    a->Visit("hover_speed_mps", &hover_speed_mps, Check().NonNegative());
    a->Visit("cost_form", &cost_form);
    a->Visit("f1_target", &f1_target);
    a->Visit("f2_form", &f2_form);
    a->Visit("f3_form", &f3_form);
  }
};

/// A tracked obstacle relative to the robot (eq:f3).
struct GazeObstacle {
  Eigen::Vector2d p_rel_W = Eigen::Vector2d::Zero();  // obstacle minus robot position (m)
  Eigen::Vector2d v_rel_W = Eigen::Vector2d::Zero();  // obstacle minus robot velocity (m/s)
};

/// The coordinate a gaze planner plans in, the actuator's (GazeActuator::Coordinate):
/// kHinge, S = {-pi-delta, ..., pi+delta}, hinge angles relative to the body
/// (the paper's cable case, the servo); kWorldYaw, S = {xi0-pi, ..., xi0+pi-delta}
/// (the body yaw).
enum class GazeCoordinate { kHinge, kWorldYaw };

struct GazeInput {
  GazeCoordinate coordinate = GazeCoordinate::kHinge;
  double reference_yaw_rad = 0.0;  // body yaw in W: kHinge angles are hinge angles relative to it (rad)
  double current_rad = 0.0;        // xi_0, real current angle in the planner's coordinate (rad)
  double last_planned_rad = 0.0;   // xi_{t-1}, same coordinate (rad)
  bool has_goal = false;
  double goal_dir_W = 0.0;         // d_g, world yaw (rad)
  Eigen::Vector2d v_W = Eigen::Vector2d::Zero();  // horizontal velocity of the robot, v_h (m/s)
  // horizontal velocity of the current plan (the setpoint's; zero while
  // hovering): the "currently planned velocity direction" the velocity
  // paradigms follow (Sec. II) (m/s)
  Eigen::Vector2d v_planned_W = Eigen::Vector2d::Zero();
  // the direction of the chosen primitive (start to end point, world yaw) and
  // whether the last planning call found one: the authors' f1 target
  bool has_path = false;
  double chosen_dir_W = 0.0;  // (rad)
  double v_max_mps = 1.5;     // the planner's cruise speed: the authors' f2 scale (m/s)
  std::vector<GazeObstacle> obstacles;
  const Sud* sud = nullptr;        // required by "multi_objective"
  double hfov_rad = DegToRad(80.0);  // theta_h (rad)
};

struct GazeResult {
  double angle_rad = 0.0;  // in the input's coordinate (hinge or world yaw), unwrapped within the candidate set
  double yaw_W = 0.0;      // the same direction as a world yaw in (-pi, pi] (rad)
  double cost = 0.0;       // F at the chosen angle (0 for the velocity planner)
};

class GazePlanner {
 public:
  virtual ~GazePlanner();
  /// Plan the next camera angle. Stateless: all state is in the input.
  virtual GazeResult Plan(const GazeInput& in) = 0;
  virtual std::string Name() const = 0;
};

/// G of eq:Gx: 0 inside [-theta_h/2, theta_h/2], theta^2 - theta_h^2/4 outside.
[[nodiscard]] double GazePenalty(double theta_rad, double hfov_rad);

/// The terms f1..f5 of eq:Fx at one candidate (unweighted), for tests and display.
struct GazeCostTerms {
  double f1 = 0.0, f2 = 0.0, f3 = 0.0, f4 = 0.0, f5 = 0.0;
};

/// The forms of f1..f3 in effect (GazeParams: each key, or cost_form's when null).
struct GazeForms {
  bool f1_chosen_primitive = false;  // f1 toward the chosen primitive (authors)
  bool f2_authors = false;
  bool f3_authors = false;
};
[[nodiscard]] GazeForms EffectiveGazeForms(const GazeParams& p);

/// Writes cost_form's choice into every null form key of gaze (f1_target,
/// f2_form, f3_form) and sud (hit_rule, miss_form), so that a dump names the
/// forms in effect; keys already set are kept.
void ResolveCostForm(GazeParams* gaze, SudParams* sud);

/// The candidate set S of the multi-objective planner in the planner's coordinate.
[[nodiscard]] std::vector<double> GazeCandidates(const GazeParams& p, GazeCoordinate coordinate, double current_rad);

/// f1..f5 at candidate angle xi (planner's coordinate).
[[nodiscard]] GazeCostTerms GazeCosts(const GazeParams& p, const GazeInput& in, double xi);

/// Planner by name: "multi_objective" (eq:Fx) or "velocity" (target d_v).
/// Throws std::invalid_argument listing the valid names for any other name.
std::unique_ptr<GazePlanner> MakeGazePlanner(const std::string& name, const GazeParams& params);

}  // namespace asaa::core
