#pragma once
// The schema of a scenario file (scenarios/*.yaml): which world, which task,
// and every parameter of the robot stack, the sensors and the physics. The
// sections sit at the top level so that `--set gaze.lambda3=0` and
// `--set camera.fov_deg=60` address them directly.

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

/// The task: fly to a goal (street) or chase an escaping goal (arena).
struct TaskConfig {
  std::string type = "street";                   // "street" or "arena"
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
    a->Visit("type", &type, Check().OneOf({"street", "arena"}).Required());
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

/// Every rate and delay of the loop, in one place (paper Sec. IV-B and V-B
/// values as defaults): the rates are the loop's schedule (sim::LoopRates);
/// ScenarioConfig::Resolve() copies the delays into the sensor parameters.
struct RatesConfig : sim::LoopRates {
  double image_delay_s = 0.03;       // capture to driver stamp (s)
  double detector_latency_s = 0.18;  // capture to detections (s, Sec. V-B)

  template <typename Archive>
  void Serialize(Archive* a) {
    sim::LoopRates::Serialize(a);
    a->Visit("image_delay_s", &image_delay_s, Check().In(0.0, 1.0));
    a->Visit("detector_latency_s", &detector_latency_s, Check().In(0.0, 5.0));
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

/// Fault injection, for testing how sweeps record failed runs.
struct DebugConfig {
  std::string fault = "none";  // "none", "abort" (process dies), "throw", "nan" (state goes non-finite),
                               // "cut_depth", "cut_pose", "cut_encoder" (that stream stops reaching the robot)
  double fault_at_s = 0.1;     // sim time of the fault (s)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("fault", &fault, Check().OneOf({"none", "abort", "throw", "nan", "cut_depth", "cut_pose", "cut_encoder"}));
    a->Visit("fault_at_s", &fault_at_s, Check().NonNegative());
  }
};

/// A whole scenario file. `world` names the world file (relative to the
/// repository root); the world's own keys are overridden with `--set world.KEY=...`.
struct ScenarioConfig {
  std::string world;
  TaskConfig task;
  RatesConfig rates;
  core::PipelineParams robot;
  CalibrationConfig calibration;
  sim::SensorParams sensors;
  sim::PhysicsParams physics;
  core::VehicleParams vehicle;
  DebugConfig debug;

  ScenarioConfig() { Resolve(); }

  /// Sets the physics step from `rates`, copies its delays into the sensor
  /// parameters, and the calibration (each null value from its truth) into the robot's.
  void Resolve() {
    robot.calibration.image_delay_s = calibration.image_delay_s.value_or(rates.image_delay_s);
    robot.calibration.encoder_step_deg = calibration.encoder_step_deg.value_or(sensors.encoder.resolution_deg);
    robot.calibration.gravity_mps2 = calibration.gravity_mps2.value_or(physics.gravity_mps2);
    robot.calibration.depth_range_m = calibration.depth_range_m.value_or(sensors.stereo.max_depth_m);
    sensors.camera.info_fov_deg = calibration.fov_deg;
    physics.dt_s = 1.0 / rates.physics_hz;
    sensors.camera.capture_delay_s = rates.image_delay_s;
    sensors.detector.latency_s = rates.detector_latency_s;
  }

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

}  // namespace asaa::scenarios
