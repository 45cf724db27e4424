#pragma once
// The schema of a scenario file (scenarios/*.yaml): which world, which task,
// and every parameter of the robot stack, the sensors and the physics. The
// sections sit at the top level so that `--set gaze.lambda3=0` and
// `--set camera.fov_deg=60` address them directly.

#include <array>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "core/pipeline.hpp"
#include "core/serialize.hpp"
#include "core/vehicle.hpp"
#include "sim/physics/physics_params.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors/sensor_params.hpp"
#include "sim/config/world_config.hpp"

namespace asaa::scenarios {

/// The task: "street" flies to a goal, "arena" chases an escaping one.
enum class TaskType { kStreet, kArena };
constexpr std::array<const char*, 2> EnumNames(TaskType) { return {"street", "arena"}; }

/// The task: fly to a goal (street) or chase an escaping goal (arena).
struct TaskConfig {
  TaskType type = TaskType::kStreet;
  Eigen::Vector3d start_W{2.0, 0.0, 1.5};        // start position, hovering (m)
  double start_yaw_deg = 0.0;                    // start heading (deg)
  Eigen::Vector3d goal_W{48.0, 0.0, 1.5};        // street: the goal; arena: the first goal (m)
  double goal_tolerance_m = 0.6;                 // street: reached within this distance (m)
  double timeout_s = 120.0;                      // episode ends here at the latest (s)
  // arena (owl and rat)
  double capture_radius_m = 0.6;                 // the goal escapes when the robot is this close (m)
  int goal_changes = 25;                         // the episode ends after this many escapes (-)
  Eigen::Vector2d arena_centre_W{0.0, 0.0};      // (m)
  double arena_half_size_m = 3.0;                // the arena is a square of twice this (m)
  double goal_margin_m = 0.6;                    // new goals keep this clearance from walls and objects (m)
  double goal_min_radius_m = 1.2;                // new goals at least this far from the centre (m)
  // crash recovery
  double safe_state_age_s = 1.0;                 // reset to a safe state at least this old (s)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("type", &type, Check().Required());
    a->Visit("start_W", &start_W, Check().In(-1e4, 1e4));
    a->Visit("start_yaw_deg", &start_yaw_deg, Check().In(-360.0, 360.0));
    a->Visit("goal_W", &goal_W, Check().In(-1e4, 1e4));
    a->Visit("goal_tolerance_m", &goal_tolerance_m, Check().Positive());
    a->Visit("timeout_s", &timeout_s, Check().In(0.01, 1e5));
    a->Visit("capture_radius_m", &capture_radius_m, Check().Positive());
    a->Visit("goal_changes", &goal_changes, Check().In(1, 100000));
    a->Visit("arena_centre_W", &arena_centre_W, Check().In(-1e4, 1e4));
    a->Visit("arena_half_size_m", &arena_half_size_m, Check().Positive());
    a->Visit("goal_margin_m", &goal_margin_m, Check().NonNegative());
    a->Visit("goal_min_radius_m", &goal_min_radius_m, Check().NonNegative());
    a->Visit("safe_state_age_s", &safe_state_age_s, Check().In(0.0, 60.0));
  }
};

/// The robot's calibration (core::RobotCalibration). A value left null is
/// measured equal to the truth named beside it, and follows that truth when
/// it is set; a number sets a calibration error. The intrinsics come with
/// every image, as the camera driver's (fov_deg, null: `camera.fov_deg`).
struct CalibrationConfig {
  std::optional<double> image_delay_s;     // T_delay (s); null: rates.image_delay_s
  std::optional<double> encoder_step_deg;  // head encoder step (deg); null: encoder.resolution_deg
  std::optional<double> gravity_mps2;      // (m/s^2); null: physics.gravity_mps2
  std::optional<double> depth_range_m;     // L_h, valid depth (m); null: stereo.max_depth_m
  std::optional<double> fov_deg;           // the intrinsics' horizontal FOV (deg); null: camera.fov_deg

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("image_delay_s", &image_delay_s, Check().In(0.0, 1.0));
    a->Visit("encoder_step_deg", &encoder_step_deg, Check().In(0.0, 10.0));
    a->Visit("gravity_mps2", &gravity_mps2, Check().In(0.0, 100.0));
    a->Visit("depth_range_m", &depth_range_m, Check().In(0.1, 1000.0));
    a->Visit("fov_deg", &fov_deg, Check().In(10.0, 170.0));
  }
};

enum class Fault { kNone, kAbort, kThrow, kNan, kCutDepth, kCutPose, kCutEncoder };
constexpr std::array<const char*, 7> EnumNames(Fault) {
  return {"none", "abort", "throw", "nan", "cut_depth", "cut_pose", "cut_encoder"};
}

/// Fault injection, for testing how sweeps record failed runs.
struct DebugConfig {
  Fault fault = Fault::kNone;  // "none", "abort" (process dies), "throw", "nan" (state goes non-finite),
                               // "cut_depth", "cut_pose", "cut_encoder" (that stream stops reaching the robot)
  double fault_at_s = 0.1;     // sim time of the fault (s)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fault", &fault);
    a->Visit("fault_at_s", &fault_at_s, Check().NonNegative());
  }
};

/// A whole scenario file. `world` names the world file (relative to the
/// repository root); the world's own keys are overridden with `--set world.KEY=...`.
struct ScenarioConfig {
  std::string world;
  TaskConfig task;
  sim::LoopRates rates;  // every rate and delay of the loop
  core::PipelineParams robot;
  CalibrationConfig calibration;
  sim::SensorParams sensors;
  sim::PhysicsParams physics;
  core::VehicleParams vehicle;
  DebugConfig debug;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("world", &world, Check().Required());
    a->Visit("task", &task, Check().Required());
    // one of core::ParadigmNames(), or a name of its own for a run of `policy` (CheckCrossFields)
    a->Visit("paradigm", &robot.paradigm);
    a->Visit("policy", &robot.policy);
    a->Visit("rates", &rates);
    a->Visit("sud", &robot.sud);
    a->Visit("gaze", &robot.gaze);
    a->Visit("gaze_rate_max_rad_s", &robot.gaze_rate_max_rad_s, Check().Positive());
    a->Visit("use_time_sync", &robot.use_time_sync);
    a->Visit("time_sync", &robot.time_sync);
    a->Visit("lifting", &robot.lifting);
    a->Visit("tracker", &robot.tracker);
    a->Visit("map", &robot.map);
    a->Visit("planner", &robot.planner);
    a->Visit("control", &robot.control);
    a->Visit("servo", &robot.servo);
    a->Visit("calibration", &calibration);
    a->Visit("camera", &sensors.camera);
    a->Visit("stereo", &sensors.stereo);
    a->Visit("detector", &sensors.detector);
    a->Visit("pose", &sensors.pose);
    a->Visit("encoder", &sensors.encoder);
    a->Visit("physics", &physics);
    a->Visit("vehicle", &vehicle);
    a->Visit("debug", &debug);
  }
};

/// The robot's calibration: each null value of `calibration:` is its truth.
inline core::RobotCalibration RobotCalibrationOf(const ScenarioConfig& c) {
  core::RobotCalibration r;
  r.image_delay_s = c.calibration.image_delay_s.value_or(c.rates.image_delay_s);
  r.encoder_step_deg = c.calibration.encoder_step_deg.value_or(c.sensors.encoder.resolution_deg);
  r.gravity_mps2 = c.calibration.gravity_mps2.value_or(c.physics.gravity_mps2);
  r.depth_range_m = c.calibration.depth_range_m.value_or(c.sensors.stereo.max_depth_m);
  return r;
}

/// The horizontal FOV of the intrinsics the camera driver sends (deg).
inline double CameraInfoFovDeg(const ScenarioConfig& c) {
  return c.calibration.fov_deg.value_or(c.sensors.camera.fov_deg);
}

}  // namespace asaa::scenarios
