#pragma once
// The loop's one schedule (docs/ARCHITECTURE.md "The schedule"): every periodic
// activity, on the world's side and the robot's, ticks on whole physics
// steps. Tick n of a channel at rate f falls on the first step s with
// s * f >= n * f_physics, so a rate that divides the physics rate ticks every
// f_physics / f steps and any other keeps its exact average rate without
// drift (30 Hz at 1 kHz: steps 0, 34, 67, 100, ...). Integral rates are
// counted in integers, so the schedule is exact and the run deterministic.

#include <cstdint>
#include <string>
#include <utility>

#include "core/serialize.hpp"

namespace asaa::sim {

/// Every rate (Hz) and delay (s) of the loop, in one place; scenario files
/// set them in `rates:` (paper Sec. IV-B and V-B values as defaults).
struct LoopRates {
  double physics_hz = 1000.0;    // fixed physics step
  double camera_hz = 30.0;       // depth frames (Sec. IV-B)
  double detector_hz = 15.0;     // detector output, on the camera's frames
  double pose_hz = 100.0;        // body pose estimate (Sec. IV-B)
  double autopilot_hz = 500.0;   // the flight controller's own state estimate
  double encoder_hz = 50.0;      // head angle (Sec. IV-B)
  double planner_hz = 20.0;      // path planning
  double control_hz = 250.0;     // position/attitude/rate cascade
  double servo_hz = 100.0;       // head servo PID
  double pedestrian_hz = 100.0;  // pedestrian (social force) updates
  double image_delay_s = 0.03;       // capture to driver stamp (s)
  double detector_latency_s = 0.18;  // capture to detections (s, Sec. V-B)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("physics_hz", &physics_hz, Check().In(100.0, 100000.0));
    a->Visit("camera_hz", &camera_hz, Check().In(1.0, 1000.0));
    a->Visit("detector_hz", &detector_hz, Check().In(0.1, 1000.0));
    a->Visit("pose_hz", &pose_hz, Check().In(1.0, 10000.0));
    a->Visit("autopilot_hz", &autopilot_hz, Check().In(10.0, 10000.0));
    a->Visit("encoder_hz", &encoder_hz, Check().In(1.0, 10000.0));
    a->Visit("planner_hz", &planner_hz, Check().In(1.0, 200.0));
    a->Visit("control_hz", &control_hz, Check().In(50.0, 2000.0));
    a->Visit("servo_hz", &servo_hz, Check().In(10.0, 2000.0));
    a->Visit("pedestrian_hz", &pedestrian_hz, Check().In(1.0, 10000.0));
    // a channel ticks at most once a physics step
    for (const auto& [key, hz] : {std::pair<const char*, double>{"camera_hz", camera_hz},
                                  {"detector_hz", detector_hz}, {"pose_hz", pose_hz},
                                  {"autopilot_hz", autopilot_hz}, {"encoder_hz", encoder_hz},
                                  {"planner_hz", planner_hz}, {"control_hz", control_hz},
                                  {"servo_hz", servo_hz}, {"pedestrian_hz", pedestrian_hz}}) {
      a->Order(key, hz, "physics_hz", physics_hz, true);
    }
    a->Visit("image_delay_s", &image_delay_s, Check().In(0.0, 1.0));
    a->Visit("detector_latency_s", &detector_latency_s, Check().In(0.0, 5.0));
  }
};

/// One channel's ticks on the physics steps (see the file comment).
class Ticker {
 public:
  Ticker() = default;
  /// Throws std::invalid_argument naming `name` when the rate is not in
  /// (0, physics_hz]: a channel ticks at most once a step.
  Ticker(double rate_hz, double physics_hz, const std::string& name);

  /// Ticks on the steps 0..step (0 for a negative step).
  [[nodiscard]] std::int64_t Count(std::int64_t step) const;
  /// The step of tick n (n >= 0); tick 0 is on step 0.
  [[nodiscard]] std::int64_t StepOf(std::int64_t n) const;
  /// True when a tick falls on this step.
  [[nodiscard]] bool At(std::int64_t step) const { return Count(step) != Count(step - 1); }
  /// Steps from the tick on or before `step` to the next tick: the period a
  /// command issued at a tick is held.
  [[nodiscard]] std::int64_t StepsToNext(std::int64_t step) const;
  /// Steps from the tick before the one on or before `step` to that tick: the
  /// period a tick catches up on (0 for tick 0).
  [[nodiscard]] std::int64_t StepsSincePrevious(std::int64_t step) const;
  /// For a caller that looks only at some steps (the detector on camera
  /// frames): true when a tick has fallen since its last true answer; ticks
  /// missed between looks are answered once.
  bool Poll(std::int64_t step);
  [[nodiscard]] double rate_hz() const { return rate_hz_; }

 private:
  double rate_hz_ = 0.0, physics_hz_ = 1.0;
  // integral rates: ticks counted exactly as floor(step * num / den) + 1
  bool integral_ = false;
  std::int64_t num_ = 0, den_ = 1;
  std::int64_t polled_ = 0;  // ticks answered by Poll
};

/// The loop's channels, built once from the rates.
struct Schedule {
  explicit Schedule(const LoopRates& rates);
  double dt_s;                                       // one physics step (s)
  double image_delay_s;                              // capture to driver stamp (s)
  double detector_latency_s;                         // capture to detections (s)
  Ticker camera, detector, pose, autopilot, encoder;  // the sensors
  Ticker planner, control, servo;                     // the robot
  Ticker pedestrians;                                 // the world
};

}  // namespace asaa::sim
