#pragma once
// The rates and delays are the loop's schedule (sim/schedule.hpp), set in
// one place, the `rates` section; the intrinsics the driver sends come from
// the robot's calibration (core::RobotCalibration::fov_deg).
// Parameters of the simulated sensors: camera, stereo depth model, detector,
// pose and encoder streams (paper Sec. IV-A, IV-B, V-B).

#include <array>
#include <string>

#include "core/serialize.hpp"

namespace asaa::sim {

struct CameraParams {
  int width = 320;                // image width (px)
  int height = 240;               // image height (px)
  double fov_deg = 80.0;          // horizontal field of view (deg)
  double near_m = 0.05;           // near clip plane (m)
  double far_m = 30.0;            // far clip plane (m)
  int render_threads = 0;         // llvmpipe worker threads: sets LP_NUM_THREADS if unset, before
                                  // the process's first context (process-wide); 0: rasterize in
                                  // the calling thread, which on one core saves the hand-off (-)
  // the depth captures skip the objects wholly beyond what the depth model
  // and the detector can report (CaptureCullDepth): the same surfaces in the
  // images and boxes, at ~27% less render CPU in the street loop, but for
  // llvmpipe's rare edge pixel (DepthIdFrame::cull_depth_m), which moves that
  // frame's noise stream; false: every object in the frustum is drawn (-)
  bool range_cull = true;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("width", &width, Check().In(8, 4096));
    a->Visit("height", &height, Check().In(8, 4096));
    a->Visit("fov_deg", &fov_deg, Check().In(10.0, 170.0));
    a->Visit("near_m", &near_m, Check().In(0.001, 10.0));
    a->Visit("far_m", &far_m, Check().In(1.0, 10000.0));
    a->Order("near_m", near_m, "far_m", far_m);
    a->Visit("render_threads", &render_threads, Check().In(0, 64));
    a->Visit("range_cull", &range_cull);
  }
};

/// How depth images are made: "model" the stereo error model on the rendered
/// depth, "sgbm" OpenCV's semi-global matcher on a rendered stereo pair,
/// "ideal" the rendered depth within the range limits.
enum class StereoMode { kModel, kSgbm, kIdeal };
constexpr std::array<const char*, 3> EnumNames(StereoMode) { return {"model", "sgbm", "ideal"}; }

/// Stereo depth: disparity noise and quantisation, range limits, and the
/// rotation motion-blur error of Sec. IV-A (eq:relative velocity).
struct StereoParams {
  StereoMode mode = StereoMode::kModel;
  double baseline_m = 0.11;          // stereo baseline (m)
  double disparity_sigma_px = 0.08;  // sub-pixel matching noise (px)
  double disparity_quant_px = 0.0625;  // disparity quantisation step, 0: none (px)
  double min_depth_m = 0.3;          // no depth below (m)
  double max_depth_m = 10.0;         // no depth beyond (m), L_h
  // motion blur: depth error std at the reference point (Sec. IV-A: 0.2 m at
  // 3 m and |v_cam| = 4.5 m/s); scales with z^2 (disparity error) and with
  // the image smear rate |v_cam| / z raised to blur_exponent.
  double blur_ref_error_m = 0.2;     // (m)
  double blur_ref_depth_m = 3.0;     // (m)
  double blur_ref_speed_mps = 4.5;   // (m/s)
  double blur_exponent = 2.0;        // growth with the smear rate (-)
  // dropouts: fraction of pixels lost grows linearly once the smear rate
  // exceeds blur_dropout_start times the reference one.
  double blur_dropout_start = 1.0;   // (-, ratio to the reference smear rate)
  double blur_dropout_gain = 0.5;    // dropout fraction per unit ratio above start (-)
  double blur_dropout_max = 0.9;     // (-)
  // sgbm mode
  int sgbm_block_size = 5;           // matching block (px, odd)
  int sgbm_num_disparities = 0;      // 0: from min_depth_m, rounded up to 16 (px)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("mode", &mode);
    a->Visit("baseline_m", &baseline_m, Check().In(0.01, 2.0));
    a->Visit("disparity_sigma_px", &disparity_sigma_px, Check().In(0.0, 10.0));
    a->Visit("disparity_quant_px", &disparity_quant_px, Check().In(0.0, 4.0));
    a->Visit("min_depth_m", &min_depth_m, Check().In(0.0, 100.0));
    a->Visit("max_depth_m", &max_depth_m, Check().In(0.1, 1000.0));
    a->Visit("blur_ref_error_m", &blur_ref_error_m, Check().In(0.0, 10.0));
    a->Visit("blur_ref_depth_m", &blur_ref_depth_m, Check().Positive());
    a->Visit("blur_ref_speed_mps", &blur_ref_speed_mps, Check().Positive());
    a->Visit("blur_exponent", &blur_exponent, Check().In(0.0, 6.0));
    a->Visit("blur_dropout_start", &blur_dropout_start, Check().In(0.0, 100.0));
    a->Visit("blur_dropout_gain", &blur_dropout_gain, Check().In(0.0, 100.0));
    a->Visit("blur_dropout_max", &blur_dropout_max, Check().In(0.0, 1.0));
    a->Visit("sgbm_block_size", &sgbm_block_size, Check().In(1, 21));
    a->Visit("sgbm_num_disparities", &sgbm_num_disparities, Check().In(0, 512));
    a->Order("min_depth_m", min_depth_m, "max_depth_m", max_depth_m);
  }
};

/// Detector standing in for YOLO (docs/ARCHITECTURE.md "One depth frame").
struct DetectorParams {
  bool enabled = true;
  int min_visible_px = 40;          // fewer visible pixels: no box (px)
  double jitter_px = 2.0;           // std of each box edge (px)
  double miss_prob_near = 0.02;     // miss probability at 0 m (-)
  double miss_prob_per_m = 0.03;    // added per metre of distance (1/m)
  double occlusion_miss_gain = 0.5;  // added per occluded fraction (-)
  double false_positive_rate = 0.01;  // false boxes per frame on static geometry (-)
  double max_range_m = 10.0;        // no detection beyond (m)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("enabled", &enabled);
    a->Visit("min_visible_px", &min_visible_px, Check().In(1, 1000000));
    a->Visit("jitter_px", &jitter_px, Check().In(0.0, 100.0));
    a->Visit("miss_prob_near", &miss_prob_near, Check().In(0.0, 1.0));
    a->Visit("miss_prob_per_m", &miss_prob_per_m, Check().In(0.0, 1.0));
    a->Visit("occlusion_miss_gain", &occlusion_miss_gain, Check().In(0.0, 10.0));
    a->Visit("false_positive_rate", &false_positive_rate, Check().In(0.0, 1.0));
    a->Visit("max_range_m", &max_range_m, Check().Positive());
  }
};

/// The robot's pose stream and the autopilot's own state estimate (same noise).
struct PoseSensorParams {
  double position_sigma_m = 0.0;    // white position noise (m)
  double yaw_sigma_rad = 0.0;       // white yaw noise (rad)
  double velocity_sigma_mps = 0.0;  // white velocity noise per axis (m/s)
  double attitude_sigma_rad = 0.0;  // white roll and pitch noise (rad)
  // the robot's pose stream describes the state this long ago and is stamped
  // with that time (a VIO latency); the autopilot's estimate is not delayed (s)
  double delay_s = 0.0;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("position_sigma_m", &position_sigma_m, Check().In(0.0, 10.0));
    a->Visit("yaw_sigma_rad", &yaw_sigma_rad, Check().In(0.0, 3.0));
    a->Visit("velocity_sigma_mps", &velocity_sigma_mps, Check().In(0.0, 10.0));
    a->Visit("attitude_sigma_rad", &attitude_sigma_rad, Check().In(0.0, 1.0));
    a->Visit("delay_s", &delay_s, Check().In(0.0, 1.0));
  }
};

struct EncoderParams {
  double resolution_deg = 0.088;    // quantisation step (deg)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("resolution_deg", &resolution_deg, Check().In(0.0, 10.0));
  }
};

struct SensorParams {
  CameraParams camera;
  StereoParams stereo;
  DetectorParams detector;
  PoseSensorParams pose;
  EncoderParams encoder;

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("camera", &camera);
    a->Visit("stereo", &stereo);
    a->Visit("detector", &detector);
    a->Visit("pose", &pose);
    a->Visit("encoder", &encoder);
  }
};

}  // namespace asaa::sim
