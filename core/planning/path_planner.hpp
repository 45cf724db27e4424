#pragma once
// Sampling path planner of paper Sec. III-E: candidate end points in
// eq:smaple region, minimum-jerk primitives to each, sorted by cost, the first
// one that passes the static and dynamic collision checks
// (eq:collision free_discrete) wins.

#include <array>
#include <algorithm>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/planning/motion_primitive.hpp"
#include "core/obstacle.hpp"
#include "core/serialize.hpp"
#include "core/static_distance.hpp"
#include "core/units.hpp"

namespace asaa::core {

/// PlannerParams::end_point_rule and unknown_space (see there).
enum class EndPointRule { kPaper, kAuthors };
constexpr std::array<const char*, 2> EnumNames(EndPointRule) { return {"paper", "authors"}; }
enum class UnknownSpace { kReject, kFree };
constexpr std::array<const char*, 2> EnumNames(UnknownSpace) { return {"reject", "free"}; }

struct PlannerParams {
  static constexpr double kPi = core::kPi;
  double theta_val_rad = 2.0 / 3.0 * kPi;  // half-angle of eq:smaple region (rad)
  double l_vis_m = 1.5;                     // candidate distance, eq:smaple region (m)
  int num_yaw_samples = 21;  // directions spread over [-theta_val, theta_val] around the goal bearing (-)
  std::vector<double> elevation_offsets_m = {0.0, 0.4, -0.4};  // end height offsets (m)
  // shorter rings (each < l_vis), tried in order only when no candidate of the
  // rings before is safe; their primitives end at rest. eq:smaple region allows
  // any |l2| <= l_vis; the authors' fixed length gets trapped where every 1.5 m
  // hop nears a wall or a pillar. Empty: the fixed length alone
  std::vector<double> fallback_lengths_m = {0.75};
  double speed_mps = 1.5;           // cruise speed: end velocity and duration estimate (m/s)
  double min_duration_s = 1.0;      // shortest primitive; short hops need it for the body-rate limit (s)
  // end velocity toward the goal (the authors' code) or along the candidate (default: with
  // theta_val = 2/3 pi, a goal-directed end velocity bends sideways candidates into walls)
  bool end_velocity_toward_goal = false;
  double d_min_static_m = 0.5;      // static D_min, eq:collision free_discrete (m)
  // "paper": eq:collision free_discrete alone, at every sample to the end, so a
  // robot inside D_min may leave it by any primitive that does not get closer;
  // "authors": the end point must also be beyond the static D_min
  // (collision_checking_with_fence), which a robot inside D_min near a wall may
  // not reach with one primitive. The dynamic check has no end-point test in either
  EndPointRule end_point_rule = EndPointRule::kPaper;
  // "reject": every checked sample and the end point must lie in a voxel
  // observed free (the authors' collision_checking_with_fence); "free":
  // never-seen space counts as free (the distance field alone; ablation)
  UnknownSpace unknown_space = UnknownSpace::kReject;
  // box centred on the robot at planning time whose samples are exempt from
  // the observed-free rule (not from the distance rule): the robot's own
  // volume, never in view of its camera; the authors free a 0.6 m cube around
  // the UAV in the map (m)
  Eigen::Vector3d self_box_m{0.6, 0.6, 0.6};
  double d_min_dynamic = 0.65;      // squared Mahalanobis threshold, eq:MDistance (-)
  // the robot's own radius (arms and rotors), added to each dynamic obstacle's
  // cylinder radius in eq:Corrected_delt_p; the static D_min already covers it (m)
  double robot_radius_m = 0.3;
  double check_dt_s = 0.05;         // sampling interval of the check (s)
  // the growth of eq:Sigma stops this long after the planning time (s); <= 0: never
  // (the paper). Ours: 0.25 t^4 sigma_a^2 is a 3 m std at 2 s for sigma_a = 1.5, so
  // a primitive from hover (T = 2 s) would be rejected near anyone within ~2.7 m
  double covariance_growth_cap_s = 1.0;
  double k_goal = 1.0;              // weight of (angle to the goal)^2 (1/rad^2)
  double k_change = 0.5;            // weight of (angle to the last choice)^2, off within goal_tolerance_m (1/rad^2)
  double goal_tolerance_m = 0.3;    // within this the goal counts as reached, PlanResult::goal_reached (m)
  double z_min_m = 0.5;             // altitude band, lower (m)
  double z_max_m = 3.0;             // altitude band, upper (m)
  bool check_feasibility = true;    // run the input feasibility test (-)
  double f_min_mps2 = 2.0;          // mass-normalised thrust, lower (m/s^2)
  double f_max_mps2 = 15.0;         // mass-normalised thrust, upper (m/s^2)
  double w_max_rad_s = 6.0;         // roll/pitch body rate limit (rad/s)
  double feasibility_min_dt_s = 0.02;  // smallest section of the recursive test (s)

  /// The longest primitive the planner samples (s): l_vis at half the cruise speed, at least min_duration_s.
  [[nodiscard]] double LongestPrimitiveS() const { return std::max(l_vis_m / (0.5 * speed_mps), min_duration_s); }
  /// Samples of the longest primitive, and sections of its feasibility test, at most (bounded work per plan).
  static constexpr double kMaxSamplesPerPrimitive = 2000.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("theta_val_rad", &theta_val_rad, Check().In(0.0, kPi));
    a->Visit("l_vis_m", &l_vis_m, Check().Positive());
    a->Visit("num_yaw_samples", &num_yaw_samples, Check().In(1, 361));
    a->Visit("elevation_offsets_m", &elevation_offsets_m, Check().In(-5.0, 5.0));
    a->Visit("fallback_lengths_m", &fallback_lengths_m, Check().Positive());
    a->Visit("speed_mps", &speed_mps, Check().Positive());
    a->Visit("min_duration_s", &min_duration_s, Check().Positive());
    a->Visit("end_velocity_toward_goal", &end_velocity_toward_goal, Check());
    a->Visit("d_min_static_m", &d_min_static_m, Check().NonNegative());
    a->Visit("end_point_rule", &end_point_rule);
    a->Visit("unknown_space", &unknown_space);
    a->Visit("self_box_m", &self_box_m, Check().In(0.0, 10.0));
    a->Visit("robot_radius_m", &robot_radius_m, Check().In(0.0, 2.0));
    a->Visit("d_min_dynamic", &d_min_dynamic, Check().NonNegative());
    a->Visit("check_dt_s", &check_dt_s, Check().Positive());
    a->Visit("covariance_growth_cap_s", &covariance_growth_cap_s, Check());
    a->Visit("k_goal", &k_goal, Check().NonNegative());
    a->Visit("k_change", &k_change, Check().NonNegative());
    a->Visit("goal_tolerance_m", &goal_tolerance_m, Check().NonNegative());
    a->Visit("z_min_m", &z_min_m, Check());
    a->Visit("z_max_m", &z_max_m, Check());
    a->Order("z_min_m", z_min_m, "z_max_m", z_max_m);
    a->Visit("check_feasibility", &check_feasibility, Check());
    a->Visit("f_min_mps2", &f_min_mps2, Check().NonNegative());
    a->Visit("f_max_mps2", &f_max_mps2, Check().Positive());
    a->Order("f_min_mps2", f_min_mps2, "f_max_mps2", f_max_mps2);
    a->Visit("w_max_rad_s", &w_max_rad_s, Check().Positive());
    a->Visit("feasibility_min_dt_s", &feasibility_min_dt_s, Check().Positive());
    // the work of one planning call is bounded: samples per candidate, sections of the feasibility test
    a->Limit("check_dt_s", std::ceil(LongestPrimitiveS() / check_dt_s), kMaxSamplesPerPrimitive,
             "samples per candidate (the longest primitive, max(l_vis_m / (speed_mps / 2), min_duration_s), "
             "over check_dt_s)");
    a->Limit("feasibility_min_dt_s", std::ceil(LongestPrimitiveS() / feasibility_min_dt_s), kMaxSamplesPerPrimitive,
             "sections of the feasibility test (the longest primitive over feasibility_min_dt_s)");
  }
};

/// The robot's state at planning time, world frame.
struct PlannerState {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // (m/s)
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  // (m/s^2)
};

/// Why a candidate was rejected.
enum PlanReason : int {
  kPlanOk = 0,
  kPlanStatic = 1,
  kPlanDynamic = 2,
  kPlanOutsideMap = 3,
  kPlanInfeasible = 4,
  kPlanAltitude = 5,
  kPlanUnseen = 6,   // a sample or the end point in space not observed free
};
inline constexpr int kNumPlanReasons = 7;

struct PlanCandidate {
  Eigen::Vector3d end_W = Eigen::Vector3d::Zero();  // end point (m)
  double cost = 0.0;       // k_goal offset^2 + k_change change^2 (-)
  bool checked = false;    // the collision check ran on it
  bool safe = false;       // it passed every check
  int reason = kPlanOk;    // PlanReason when rejected
  double yaw_offset_rad = 0.0;  // direction relative to the goal bearing (rad)
  double angle_to_goal_rad = 0.0;  // 3-D angle between l1 and l2, eq:smaple region2 (rad)
  bool fallback = false;   // on a fallback ring: the primitive ends at rest
};

struct PlanResult {
  bool has_path = false;
  MotionPrimitive primitive;  // time relative to t0_s
  double t0_s = 0.0;          // absolute start time of the primitive (s)
  std::vector<PlanCandidate> candidates;  // in cost order
  int chosen = -1;            // index into candidates, -1 if none
  bool goal_reached = false;  // the robot is within goal_tolerance_m of the goal

  /// Checked candidates found unsafe, counted by reason (index 0 unused).
  [[nodiscard]] std::array<int, kNumPlanReasons> RejectedByReason() const {
    std::array<int, kNumPlanReasons> n{};
    for (const PlanCandidate& c : candidates) {
      if (c.checked && !c.safe && c.reason > 0 && c.reason < kNumPlanReasons) ++n[c.reason];
    }
    return n;
  }
};

/// Distance terms of one check, exposed for tests and the visualisation.
/// Squared Mahalanobis distance (eq:MDistance) from p_W to the obstacle's
/// cylinder at absolute time t_s, with the height rule and the radial
/// correction of eq:Corrected_delt_p (0 inside the cylinder).
/// The covariance is taken at cov_t_s (the planner passes the capped time;
/// NaN: at t_s).
double SquaredMahalanobisToCylinder(const ObstaclePrediction& o, const Eigen::Vector3d& p_W,
                                    double t_s, double cov_t_s = std::nan(""));

/// Plans at 20 Hz or so. State kept between calls: the direction of the last
/// chosen candidate (for the change cost); it is set by Plan() when a path is
/// found and cleared by ResetMemory().
class PathPlanner {
 public:
  explicit PathPlanner(const PlannerParams& params);

  /// One planning cycle at absolute time t_s from state s towards goal_W.
  PlanResult Plan(double t_s, const PlannerState& s, const Eigen::Vector3d& goal_W,
                  const StaticDistance& map, const std::vector<ObstaclePrediction>& obstacles);

  /// Unit direction of the last chosen candidate (world), if any.
  [[nodiscard]] const std::optional<Eigen::Vector3d>& last_direction_W() const { return last_dir_W_; }
  void set_last_direction_W(const std::optional<Eigen::Vector3d>& d) { last_dir_W_ = d; }
  void ResetMemory() { last_dir_W_.reset(); }
  [[nodiscard]] const PlannerParams& params() const { return params_; }

  /// The checks one candidate goes through, in this order: altitude band,
  /// input feasibility, static (eq:collision free_discrete with D_min and
  /// "outside the map is unsafe"; the end point itself above D_min only with
  /// end_point_rule "authors"), observed free (unknown_space), then every
  /// dynamic obstacle (eq:collision free_discrete with d_min_dynamic). Returns a PlanReason.
  [[nodiscard]] int CheckPrimitive(double t0_s, const MotionPrimitive& m,
                                   const StaticDistance& map,
                                   const std::vector<ObstaclePrediction>& obstacles) const;

 private:
  PlannerParams params_;
  std::optional<Eigen::Vector3d> last_dir_W_;
  // scratch buffer, reused between calls (carries no state)
  std::vector<Eigen::Vector3d> samples_;
};

}  // namespace asaa::core
