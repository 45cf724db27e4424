#pragma once
// The fixed-step multi-rate closed loop (docs/ARCHITECTURE.md "Messages in, commands out"): the
// world and its sensors on one side, the robot stack on the other, passing
// only timestamped messages. Every periodic activity ticks on whole physics
// steps of the one schedule (sim/schedule.hpp), so the run is deterministic.

#include <cstdint>
#include <memory>
#include <vector>

#include "core/messages.hpp"
#include "core/pipeline.hpp"
#include "core/vehicle.hpp"
#include "sim/physics/physics_params.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors/sensor_params.hpp"
#include "core/module_timer.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/physics/world.hpp"
#include "sim/config/world_config.hpp"

namespace asaa::sim {

struct LoopSetup {
  WorldConfig world;
  LoopRates rates;  // the schedule: every rate and delay
  PhysicsParams physics;
  SensorParams sensors;
  core::VehicleParams vehicle;
  core::PipelineParams robot;
  core::RobotCalibration calibration;  // what the robot was told about its hardware
  double camera_info_fov_deg = 80.0;   // the intrinsics the camera driver sends (deg)
  std::uint64_t seed = 1;
};

class ClosedLoop {
 public:
  explicit ClosedLoop(const LoopSetup& setup);
  // the world, the sensors and the robot hold a pointer to timer_: never copied or moved
  ClosedLoop(const ClosedLoop&) = delete;
  ClosedLoop& operator=(const ClosedLoop&) = delete;

  /// Advances one physics step: sensor messages in, robot periodic work,
  /// commands out, physics. Collision events of the step go to StepEvents().
  void Step();

  [[nodiscard]] double Time() const { return world_->Time(); }
  [[nodiscard]] std::int64_t StepIndex() const { return step_; }
  [[nodiscard]] const std::vector<CollisionEvent>& StepEvents() const { return events_; }
  /// The messages delivered in the last step (for recording and videos).
  [[nodiscard]] const SensorOutbox& StepMessages() const { return outbox_; }

  World& world() { return *world_; }
  const World& world() const { return *world_; }
  Sensors& sensors() { return *sensors_; }
  const Sensors& sensors() const { return *sensors_; }
  core::Pipeline& robot() { return *robot_; }
  const core::Pipeline& robot() const { return *robot_; }
  const LoopSetup& setup() const { return setup_; }
  /// The ticks of every channel (sensors, robot, pedestrians).
  const Schedule& schedule() const { return schedule_; }
  /// The CPU split per module of the steps (off until timer().Start()).
  core::ModuleTimer& timer() { return timer_; }
  const core::ModuleTimer& timer() const { return timer_; }

  /// Puts the robot back at a safe hovering state (after a crash).
  void ResetRobot(const Eigen::Vector3d& p_WB, double yaw_rad);
  /// Fault injection (debug.fault=cut_depth, cut_pose, cut_encoder): no
  /// message of that stream reaches the robot from now on.
  enum class Stream { kDepth, kPose, kEncoder };
  void CutStream(Stream s) { cut_[static_cast<int>(s)] = true; }

 private:
  LoopSetup setup_;
  Schedule schedule_;
  std::unique_ptr<World> world_;
  std::unique_ptr<Sensors> sensors_;
  std::unique_ptr<core::Pipeline> robot_;
  std::int64_t step_ = 0;
  bool cut_[3] = {false, false, false};  // per Stream
  core::RotorCommand rotors_;
  core::HeadCommand head_;
  SensorOutbox outbox_;
  std::vector<CollisionEvent> events_;
  core::ModuleTimer timer_;  // instrumentation only: reads clocks, changes nothing
};

}  // namespace asaa::sim
