#pragma once
// The robot stack wired together (docs/ARCHITECTURE.md "Messages in, commands out"):
// time sync, detection lifting, tracker, local map + EDF, SUD, gaze planner,
// path planner, flight and servo controllers. It consumes only timestamped
// sensor messages and emits rotor and head commands; it never sees truth.

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/perception/detection_lifting.hpp"
#include "core/control/flight_controller.hpp"
#include "core/gaze/gaze_actuator.hpp"
#include "core/gaze/gaze_planner.hpp"
#include "core/gaze/gaze_policy.hpp"
#include "core/map/local_map.hpp"
#include "core/messages.hpp"
#include "core/module_timer.hpp"
#include "core/obstacle.hpp"
#include "core/planning/path_planner.hpp"
#include "core/serialize.hpp"
#include "core/control/servo_controller.hpp"
#include "core/gaze/sud.hpp"
#include "core/perception/time_sync.hpp"
#include "core/perception/tracker.hpp"
#include "core/vehicle.hpp"

namespace asaa::core {

/// The four paradigms (docs/ARCHITECTURE.md "Paradigms").
enum class Paradigm { kAsaa, kRotatingVelocity, kYawPlanned, kYawVelocity };

/// All paradigm names, in the order of the enum.
const std::vector<std::string>& ParadigmNames();
/// Parses a paradigm name; throws std::invalid_argument listing the valid ones.
Paradigm ParseParadigm(const std::string& name);
const char* ToString(Paradigm p);
/// A paradigm is a gaze planner times an actuator (Sec. V-A): asaa is the
/// multi-objective planner on the servo, rotating_velocity the velocity
/// planner on the servo, yaw_planned and yaw_velocity the same on the body yaw.
struct ParadigmParts {
  const char* gaze_planner;  // MakeGazePlanner's name
  ActuatorKind actuator;
};
ParadigmParts PartsOf(Paradigm p);

/// What the robot was told about its own hardware (a calibration file): the
/// scenario's `calibration:` section, each value equal to the truth unless
/// set. The intrinsics arrive with every image (DepthImage::K).
struct RobotCalibration {
  double image_delay_s = 0.03;       // T_delay, capture to driver stamp (s, Sec. IV-B)
  double encoder_step_deg = 0.088;   // head encoder step (deg)
  double gravity_mps2 = kGravity_mps2;  // (m/s^2)
  double depth_range_m = 10.0;       // L_h, the camera's valid depth (m, Sec. III-A)
};

/// A gaze policy of the user's instead of a paradigm's planner (gaze_policy.hpp).
struct PolicyParams {
  // a registered policy ("multi_objective", "velocity", a C++ policy) or
  // path/to/file.py:Class; empty: the paradigm's planner
  std::string name;
  std::string actuator;  // "servo" or "body_yaw", with name; empty: the paradigm's
  // a Python policy call that takes longer fails the run (s)
  double budget_s = 0.05;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("name", &name);
    a->Visit("actuator", &actuator, Check().OneOf({"", "servo", "body_yaw"}));
    a->Visit("budget_s", &budget_s, Check().Positive());
  }
};

/// Everything the robot stack is configured with, shared by all paradigms
/// except the one `paradigm` key.
struct PipelineParams {
  // one of ParadigmNames(), or the name of a run of `policy`
  std::string paradigm = "asaa";
  PolicyParams policy;
  SudParams sud;
  GazeParams gaze;
  TimeSyncParams time_sync;
  LiftingParams lifting;
  TrackerParams tracker;
  MapParams map;
  PlannerParams planner;
  FlightControllerParams control;
  ServoParams servo;
  double gaze_rate_max_rad_s = 1.2;  // limit on the gaze rate, servo or body yaw (Sec. IV-A)
  bool use_time_sync = true;         // false: use the newest pose and angle (ablation)
};

/// The planner and actuator a configuration names: its paradigm's, or its
/// policy's (PolicyParams). Throws std::invalid_argument for a bad name.
struct GazeParts {
  std::string policy;
  ActuatorKind actuator;
};
GazeParts GazePartsOf(const PipelineParams& p);

/// A snapshot of what the robot believes, for metrics and videos.
struct PipelineDebug {
  bool has_goal = false;
  bool has_path = false;           // the last planning call found a path
  bool hovering_no_path = false;   // hovering because no path was found
  PlanResult last_plan;
  double last_plan_t_s = 0.0;
  std::vector<ObstaclePrediction> obstacles;  // predictions at the last planning call
  double gaze_target_yaw_W = 0.0;  // last gaze plan, world yaw (rad)
  double camera_yaw_W = 0.0;       // estimated camera yaw (rad)
  FlightSetpoint setpoint;         // the last setpoint sent to the flight controller
  int depth_frames = 0;
  int detections_frames = 0;
  int map_insert_frames = 0;       // depth frames that inserted at least one end voxel
  long candidates_checked = 0;     // candidates the planner has checked, all calls
  // messages as they arrived, synced or not (the input streams' health)
  int depth_msgs = 0, pose_msgs = 0, head_angle_msgs = 0;
  int sync_failures = 0;           // images or detections dropped for lack of synced pose
  int startup_drops = 0;           // of those, before the first image in use (not counted above)
};

/// What the robot stack publishes for the meters, the trace writer and the
/// video: message-level values at one time, so that none of them reads a
/// module. Built on request (Pipeline::Snapshot), at the reader's rate.
struct RobotSnapshot {
  double t_s = 0.0;
  std::string paradigm;                         // the paradigm's (or the policy run's) name
  PipelineDebug status;                         // flags, last plan, gaze target, setpoint
  std::vector<ObstaclePrediction> predictions;  // at t_s, as the planner predicts (eq:Sigma)
  std::vector<int> confirmed_track_ids;         // every confirmed track, predicted or not
  std::vector<double> sud_values;               // per SUD direction (Sec. III-A), in [l_min, l_max]
  std::vector<double> sud_dirs_W;               // world yaw of each direction (rad)
  double sud_l_min = 0.0, sud_l_max = 1.0;
};

class Pipeline {
 public:
  /// `calibration`: what the robot was told about its hardware (the truth's
  /// values unless the scenario sets an error).
  Pipeline(const PipelineParams& params, const VehicleParams& vehicle, const RobotCalibration& calibration = {});

  /// The loop's timer, which the robot's modules mark (none: untimed).
  void SetTimer(ModuleTimer* timer) { timer_ = timer; }

  /// A new goal from the task (mission command).
  void SetGoal(const Eigen::Vector3d& goal_W);
  /// A mission command: look along world yaw yaw_W (rad) instead of where the
  /// gaze planner would, from the next depth frame on, realised like any gaze
  /// target (servo or body yaw, under the same rate limit); std::nullopt hands
  /// the gaze back to the planner.
  void SetGazeOverride(std::optional<double> yaw_W);
  /// Sensor messages, delivered at the time they arrive.
  void OnPose(const PoseStamped& pose);
  void OnAutopilotState(const PoseStamped& state);
  void OnHeadAngle(const HeadAngleStamped& angle);
  void OnDepth(const DepthImage& image);
  void OnDetections(const Detections& detections);

  /// Periodic work, called by the loop on its schedule (rates.planner_hz,
  /// control_hz, servo_hz); dt_s is the period the command is held.
  void StepPlanner(double t_s);
  RotorCommand StepControl(double t_s, double dt_s);
  HeadCommand StepServo(double t_s, double dt_s);

  /// Forget the plan and controller state and hover where the robot is
  /// (after a crash reset). The map and the tracks are kept.
  void ResetMotion(double t_s);

  [[nodiscard]] const std::string& paradigm() const { return params_.paradigm; }
  [[nodiscard]] const GazePolicy& policy() const { return *policy_; }
  /// What the policy was given at the last gaze update (its `sud` points into this pipeline).
  [[nodiscard]] const GazeObservation& last_observation() const { return last_obs_; }
  /// What realises the gaze target (the servo or the body yaw).
  [[nodiscard]] const GazeActuator& actuator() const { return *actuator_; }
  [[nodiscard]] const PipelineParams& params() const { return params_; }
  [[nodiscard]] const PipelineDebug& debug() const { return debug_; }
  /// The published state at t_s (predictions for t_s).
  [[nodiscard]] RobotSnapshot Snapshot(double t_s) const;
  [[nodiscard]] const Sud& sud() const { return sud_; }
  /// The map, its distance field first brought up to date with the frames
  /// since the last plan, timed as the map's work (counted with its frames):
  /// a reader outside the robot (a meter, a trace) sees what the planner
  /// would, and the map's time stays whole whoever reads first.
  [[nodiscard]] const LocalMap& map() const;
  [[nodiscard]] const Tracker& tracker() const { return tracker_; }

 private:
  // the distance field of the frames since it was last brought up to date, timed as the map's
  void UpdateMapField() const;
  // the camera pose from a body pose and a hinge angle
  Eigen::Isometry3d CameraPose(const PoseStamped& pose, double head_angle_rad) const;
  // the synced pose and head angle for an image stamp; false when unavailable
  SyncStatus SyncFor(double image_stamp_s, PoseStamped* pose, double* head_angle_rad, double* t_capture);
  // map, SUD and gaze for one image; its sync status (kOk: used)
  SyncStatus UseDepth(const DepthImage& image);
  // the held images whose pose has arrived, in order
  void ReleaseHeldImages();
  // a dropped image or detection frame: a sync failure, or a start-up drop
  void CountDropped(double stamp_s);
  bool used_image_ = false;
  double first_used_stamp_s_ = 0.0;
  // SUD and gaze for a synced frame; theta_h from the image's intrinsics
  void UpdateGaze(double t_s, const PoseStamped& pose, double head_angle_rad, double hfov_rad);
  FlightSetpoint CurrentSetpoint(double t_s) const;

  PipelineParams params_;
  VehicleParams vehicle_;
  RobotCalibration calibration_;

  TimeSync sync_;
  Sud sud_;
  std::unique_ptr<GazePolicy> policy_;
  std::unique_ptr<GazeActuator> actuator_;
  Tracker tracker_;
  LocalMap map_;
  PathPlanner planner_;
  FlightController controller_;

  // newest inputs
  bool have_pose_ = false, have_state_ = false, have_angle_ = false;
  PoseStamped pose_;
  PoseStamped state_;
  HeadAngleStamped angle_;

  // depth images kept for detection lifting: (image, T_WC, capture time)
  struct StoredImage {
    DepthImage image;
    Eigen::Isometry3d T_WC;
    double t_capture_s;
  };
  std::deque<StoredImage> images_;
  // detection frames that arrived before their image (detector latency below
  // the image delay), lifted when it arrives; in image stamp order
  std::deque<Detections> pending_detections_;
  // depth images that arrived before the pose and head angle of their capture
  // time (a pose stream delayed more than the image), used when those arrive
  std::deque<DepthImage> held_images_;
  // lift a detection frame with its image and update the tracker
  void LiftAndTrack(const Detections& detections, const StoredImage& match);
  void LiftPendingDetections();

  // goal and plan
  bool has_goal_ = false;
  Eigen::Vector3d goal_W_ = Eigen::Vector3d::Zero();
  bool has_plan_ = false;
  MotionPrimitive plan_;
  double plan_t0_s_ = 0.0;
  double chosen_dir_W_ = 0.0;  // world yaw of the chosen primitive, start to end point (rad)
  Eigen::Vector3d hover_p_W_ = Eigen::Vector3d::Zero();
  bool hover_set_ = false;

  // gaze
  bool sud_initialised_ = false;
  Eigen::Vector3d sud_last_p_W_ = Eigen::Vector3d::Zero();
  double gaze_last_planned_ = 0.0;   // xi_{t-1} in the actuator's coordinate
  std::optional<double> gaze_override_yaw_W_;  // commanded gaze, world yaw (rad), see SetGazeOverride
  bool actuator_started_ = false;    // the first pose has set the held yaw

  GazeObservation last_obs_;

  PipelineDebug debug_;
  ModuleTimer* timer_ = nullptr;  // instrumentation only: reads clocks, changes nothing
};

}  // namespace asaa::core
