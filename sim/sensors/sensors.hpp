#pragma once
// sim::Sensors: driven by the sim clock, turns the world state into the
// timestamped messages core/ consumes (depth, detections, pose, autopilot
// state, head encoder), each appended when it becomes available.

#include <cstdint>
#include <deque>
#include <memory>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/vehicle.hpp"
#include "sim/sensors/depth_model.hpp"
#include "sim/sensors/detector_model.hpp"
#include "core/module_timer.hpp"
#include "sim/render/renderer.hpp"
#include "sim/schedule.hpp"
#include "sim/sensors/sensor_params.hpp"
#include "sim/sensors/stereo_matcher.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"

namespace asaa::sim {

struct SensorOutbox {
  std::vector<core::PoseStamped> poses;       // pose estimate (pose.rate_hz)
  std::vector<core::PoseStamped> autopilot;   // flight controller state (pose.autopilot_rate_hz)
  std::vector<core::HeadAngleStamped> head_angles;
  std::vector<core::DepthImage> depth_images;
  std::vector<core::Detections> detections;
  void Clear();
};

/// The depth (m) beyond which a depth capture need not draw an object
/// (Renderer::RenderDepthId's cull_depth_m; +inf with camera.range_cull
/// false): the depth model and the ideal mode report nothing beyond
/// stereo.max_depth_m, and a capture the detector sees (`detect`) needs
/// DetectorModel::CullDepth for pedestrians of bounding radius ped_bound_r (m).
double CaptureCullDepth(const SensorParams& p, bool detect, double ped_bound_r);

/// The camera pose in W: T_WH * translation(p_HC) (C and H share axes).
Eigen::Isometry3d CameraPoseFromQuad(const QuadState& quad, const core::VehicleParams& vehicle);

class Sensors {
 public:
  /// The sensors tick on the schedule's camera, detector, pose, autopilot and
  /// encoder channels, with its delays; each image carries the intrinsics
  /// of a horizontal FOV of info_fov_rad (the driver's camera info, from the
  /// robot's calibration file).
  Sensors(const SensorParams& params, double info_fov_rad, const WorldConfig& world,
          const core::VehicleParams& vehicle, const Schedule& schedule, std::uint64_t seed);
  ~Sensors();
  Sensors(const Sensors&) = delete;
  Sensors& operator=(const Sensors&) = delete;

  /// Called every physics step (its index `step`, its time t_s). Renders only
  /// on camera ticks (instance ids only on the first camera tick at or after
  /// each detector tick); appends
  /// depth at capture + rates.image_delay_s (stamped then, as a driver does),
  /// detections at capture + rates.detector_latency_s (for captures at the detector's
  /// rate, empty lists included), pose, autopilot and encoder at their rates.
  void Step(std::int64_t step, double t_s, const QuadState& quad, const std::vector<PedestrianState>& peds,
            SensorOutbox* out);

  /// Clears `out` (as SensorOutbox::Clear) and keeps the pixel buffers of
  /// its depth images for the next captures: call it instead of Clear once
  /// the messages have been consumed, to render without reallocating.
  void Recycle(SensorOutbox* out);

  /// The camera's true intrinsics (what it renders with).
  const core::CameraIntrinsics& Intrinsics() const { return K_; }
  /// The last rendered truth frame (for videos and metrics); its instance
  /// ids only at the detector's captures, else empty.
  const DepthIdFrame& LastFrame() const { return frame_; }
  /// Capture time of LastFrame(); negative before the first capture.
  double LastCaptureTime() const { return last_capture_s_; }
  const SensorParams& Params() const { return p_; }
  Renderer& GetRenderer() { return *renderer_; }
  /// Captures mark their rendering and depth noise on `timer` (may be null).
  void SetTimer(core::ModuleTimer* timer) { timer_ = timer; }

 private:
  void Capture(std::int64_t step, double t, const QuadState& quad, const std::vector<PedestrianState>& peds);
  core::PoseStamped NoisyPose(double t, const QuadState& quad, std::mt19937_64* rng) const;

  SensorParams p_;
  core::VehicleParams vehicle_;
  core::CameraIntrinsics K_;       // the truth: rendering, detector boxes
  core::CameraIntrinsics K_info_;  // what the driver reports with each image
  std::unique_ptr<Renderer> renderer_;
  DepthModel depth_model_;
  std::unique_ptr<StereoMatcher> matcher_;
  DetectorModel detector_;
  double image_delay_s_, detector_latency_s_;  // the schedule's delays (s)
  std::mt19937_64 rng_depth_, rng_detect_, rng_pose_;
  std::deque<std::pair<double, QuadState>> past_;  // (time, state) of the last pose.delay_s
  Ticker cam_, det_, pose_, autopilot_, encoder_;
  DepthIdFrame frame_;
  DepthIdFrame full_frame_;  // the frame with nothing culled, when the detector needs it
  double last_capture_s_ = -1.0;
  std::vector<uint8_t> left_, right_;
  std::deque<core::DepthImage> pending_depth_;
  std::vector<std::vector<float>> spare_depth_;  // buffers back from Recycle
  std::deque<core::Detections> pending_det_;
  core::ModuleTimer* timer_ = nullptr;  // instrumentation only
};

}  // namespace asaa::sim
