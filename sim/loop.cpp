#include "sim/loop.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "core/units.hpp"

namespace asaa::sim {

ClosedLoop::ClosedLoop(const LoopSetup& setup) : setup_(setup), schedule_(setup.rates) {
  world_ = std::make_unique<World>(setup_.world, setup_.physics, schedule_.dt_s, setup_.vehicle, setup_.seed);
  // the sensors' noise has its own stream, distinct from the pedestrians'
  sensors_ = std::make_unique<Sensors>(setup_.sensors, core::DegToRad(setup_.camera_info_fov_deg), setup_.world,
                                       setup_.vehicle, schedule_,
                                       setup_.seed * 0x9E3779B97F4A7C15ULL + 17);
  const core::PipelineParams& robot = setup_.robot;
  robot_ = std::make_unique<core::Pipeline>(robot, setup_.vehicle, setup_.calibration);
  world_->SetHeadLocked(robot_->actuator().HeadLocked());
  world_->SetTimer(&timer_);
  robot_->SetTimer(&timer_);
  sensors_->SetTimer(&timer_);
  rotors_.omega_rad_s.fill(setup_.vehicle.HoverOmega(setup_.physics.gravity_mps2));
}

void ClosedLoop::ResetRobot(const Eigen::Vector3d& p_WB, double yaw_rad) {
  world_->ResetQuad(p_WB, yaw_rad);
  robot_->ResetMotion(Time());
  rotors_.omega_rad_s.fill(setup_.vehicle.HoverOmega(setup_.physics.gravity_mps2));
  head_ = core::HeadCommand{};
}

void ClosedLoop::Step() {
  const double t = world_->Time();
  const double dt = schedule_.dt_s;

  // world -> robot: the messages that arrive now (the last step's are consumed)
  sensors_->Recycle(&outbox_);
  sensors_->Step(step_, t, world_->Quad(), world_->Pedestrians(), &outbox_);
  if (cut_[0]) outbox_.depth_images.clear();
  if (cut_[1]) outbox_.poses.clear();
  if (cut_[2]) outbox_.head_angles.clear();
  for (const auto& m : outbox_.poses) robot_->OnPose(m);
  for (const auto& m : outbox_.autopilot) robot_->OnAutopilotState(m);
  for (const auto& m : outbox_.head_angles) robot_->OnHeadAngle(m);
  // the robot marks its modules on timer_ itself
  for (const auto& m : outbox_.depth_images) robot_->OnDepth(m);
  for (const auto& m : outbox_.detections) robot_->OnDetections(m);

  // robot periodic work
  if (schedule_.planner.At(step_)) robot_->StepPlanner(t);
  if (schedule_.control.At(step_))
    rotors_ = robot_->StepControl(t, schedule_.control.StepsToNext(step_) * dt);
  if (schedule_.servo.At(step_)) head_ = robot_->StepServo(t, schedule_.servo.StepsToNext(step_) * dt);

  // robot -> world: the pedestrians catch up on the period since their last tick
  if (step_ > 0 && schedule_.pedestrians.At(step_))
    world_->StepPedestrians(schedule_.pedestrians.StepsSincePrevious(step_) * dt);
  world_->Step(rotors_, head_);
  events_ = world_->TakeNewEvents();
  ++step_;
}

}  // namespace asaa::sim
