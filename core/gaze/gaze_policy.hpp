#pragma once
// The gaze policy seam: at each gaze update (every used depth frame) a policy
// gets what the robot knows, and only that, and returns where the camera axis
// should point. The actuator (servo or body yaw, gaze_actuator.hpp) realises
// it under the rate limit. The two built-in planners of Sec. III-B
// ("multi_objective", eq:Fx; "velocity", along the planned velocity) are
// policies like any other; users add theirs by name (RegisterGazePolicy) or
// through a resolver (a Python file, tools/python).

#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "core/gaze/gaze_actuator.hpp"
#include "core/gaze/gaze_planner.hpp"
#include "core/gaze/sud.hpp"

namespace asaa::core {

/// A confirmed track as the planner predicts it at the observation's time.
struct GazeTrack {
  int id = -1;
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // centre at t_s (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // (m/s)
  Eigen::Matrix3d P_W = Eigen::Matrix3d::Zero();  // position covariance at t_s, eq:Sigma (m^2)
  double radius_m = 0.0, height_m = 0.0;          // its cylinder (m)
  double last_seen_s = 0.0;                       // capture time of its last detection (s)
};

/// What the robot knows at one gaze update. World frame W (REP-103), SI units.
struct GazeObservation {
  double t_s = 0.0;                                // the depth frame's driver stamp (s)
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();   // estimated body position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();   // estimated body velocity (m/s)
  double body_yaw_W = 0.0;                         // estimated body yaw (rad)
  double hinge_rad = 0.0;                          // encoder: camera yaw relative to the body (rad)
  double camera_yaw_W = 0.0;                       // body_yaw_W + hinge_rad, wrapped (rad)
  bool has_goal = false;
  Eigen::Vector3d goal_W = Eigen::Vector3d::Zero();  // (m)
  Eigen::Vector3d v_planned_W = Eigen::Vector3d::Zero();  // the plan's setpoint velocity, zero hovering (m/s)
  bool has_path = false;                           // the last planning call found a path
  double chosen_dir_W = 0.0;                       // its primitive's yaw, start to end (rad)
  std::vector<double> sud_dirs_W;                  // the SUD's directions (rad), Sec. III-A
  std::vector<double> sud_values;                  // L per direction, in [sud_l_min, sud_l_max] (-)
  double sud_l_min = 0.0, sud_l_max = 1.0;
  std::vector<GazeTrack> tracks;                   // confirmed, predicted to t_s
  double hfov_rad = 0.0;                           // the camera's horizontal FOV (rad)
  double rate_max_rad_s = 0.0;                     // the actuator's rate limit (rad/s)
  ActuatorKind actuator = ActuatorKind::kServo;
  double last_target_yaw_W = 0.0;                  // the previous update's target (rad)
  // for the built-in planners, which keep the paper's coordinates (C++ only):
  // the SUD itself and the actuator's coordinate values of xi_0 and xi_{t-1}
  const Sud* sud = nullptr;
  GazeCoordinate coordinate = GazeCoordinate::kHinge;
  double current_rad = 0.0;
  double last_planned_rad = 0.0;
  double v_max_mps = 0.0;                          // the planner's cruise speed (m/s)
};

/// A policy that failed at run time (raised, returned no finite yaw, took
/// too long); the run ends as failed with this reason.
class GazePolicyError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class GazePolicy {
 public:
  virtual ~GazePolicy();
  /// The target of the camera axis. A policy that cannot answer throws
  /// std::runtime_error with the reason; the run fails with it.
  virtual GazeTarget Plan(const GazeObservation& obs) = 0;
  [[nodiscard]] virtual std::string Name() const = 0;
};

/// What a policy is built with.
struct GazePolicyContext {
  std::string name;      // as named in the configuration
  GazeParams gaze;       // the gaze section (lambdas, resolution, forms)
  double budget_s = 0.05;  // policy.budget_s: a slower call fails the run (Python policies)
};

using GazePolicyFactory = std::function<std::unique_ptr<GazePolicy>(const GazePolicyContext&)>;

/// Registers a policy under `name` (C++ policies; static registration is
/// fine). Throws std::invalid_argument when the name is taken or empty.
void RegisterGazePolicy(const std::string& name, GazePolicyFactory factory);
/// Registers a factory for every name `accepts` (e.g. "file.py:Class").
void RegisterGazePolicyResolver(std::function<bool(const std::string&)> accepts, GazePolicyFactory factory);
/// The policy `context.name`; throws std::invalid_argument listing the registered names.
[[nodiscard]] std::unique_ptr<GazePolicy> MakeGazePolicy(const GazePolicyContext& context);
/// True when MakeGazePolicy would find a factory for `name`.
[[nodiscard]] bool IsGazePolicy(const std::string& name);
/// Registered names, sorted.
[[nodiscard]] std::vector<std::string> GazePolicyNames();

/// The GazeInput a built-in planner gets from an observation.
[[nodiscard]] GazeInput PlannerInput(const GazeObservation& obs);

/// Registers a C++ policy at static initialisation:
///   ASAA_REGISTER_GAZE_POLICY(look_behind, LookBehind);
/// where LookBehind has a constructor taking const GazePolicyContext&.
#define ASAA_REGISTER_GAZE_POLICY(name, Type)                                                         \
  static const bool asaa_gaze_policy_registered_##name = [] {                                       \
    ::asaa::core::RegisterGazePolicy(#name, [](const ::asaa::core::GazePolicyContext& c) {           \
      return std::unique_ptr<::asaa::core::GazePolicy>(new Type(c));                                 \
    });                                                                                             \
    return true;                                                                                    \
  }()

}  // namespace asaa::core
