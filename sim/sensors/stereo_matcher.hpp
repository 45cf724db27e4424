#pragma once
// Real stereo mode: left and right colour renders (the right camera sits at
// -baseline along y of C, i.e. to the right) matched with OpenCV's StereoSGBM.

#include <cstdint>
#include <memory>
#include <vector>

#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "sim/sensors/sensor_params.hpp"

namespace asaa::sim {

/// The right camera's pose from the left one's (T_WC).
Eigen::Isometry3d RightCameraPose(const Eigen::Isometry3d& T_WC_left, double baseline_m);

class StereoMatcher {
 public:
  StereoMatcher(const StereoParams& params, const core::CameraIntrinsics& K);
  ~StereoMatcher();
  StereoMatcher(const StereoMatcher&) = delete;
  StereoMatcher& operator=(const StereoMatcher&) = delete;

  /// Depth of the left image (0: no match), from rgb images (h x w x 3).
  void Compute(const std::vector<uint8_t>& left_rgb, const std::vector<uint8_t>& right_rgb,
               std::vector<float>* depth_out);
  [[nodiscard]] int NumDisparities() const { return num_disp_; }

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  StereoParams p_;
  core::CameraIntrinsics K_;
  int num_disp_;
};

}  // namespace asaa::sim
