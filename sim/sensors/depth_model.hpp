#pragma once
// Stereo depth model (default mode): depth -> disparity f B / z -> sub-pixel
// noise -> quantisation -> depth, so the error grows as z^2; no depth outside
// [min_depth_m, max_depth_m]; plus the rotation motion-blur error of
// Sec. IV-A as a function of |v_cam| (eq:relative velocity), with dropouts.

#include <random>
#include <vector>

#include "core/messages.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensor_params.hpp"

namespace asaa::sim {

class DepthModel {
 public:
  DepthModel(const StereoParams& params, const core::CameraIntrinsics& K);

  /// Noisy depth (0: no depth) from the truth frame. Per-pixel normal noise
  /// is exact (ziggurat method, 32 bits per sample from a SplitMix64 stream
  /// seeded by one draw of rng per frame), drawn only for pixels with a
  /// return in range; deterministic given the rng. depth_out is resized to
  /// the frame and fully written (reuse it across frames). v_cam_rot_rad_s is the
  /// camera's yaw rate (xi_dot + psi_dot); a pixel at depth z moves at
  /// |v_cam| = z |omega| relative to the camera (eq:relative velocity).
  void Apply(const DepthIdFrame& truth, double v_cam_rot_rad_s, std::mt19937_64* rng,
             std::vector<float>* depth_out) const;

  /// Std of the stereo (no blur) depth error at z, first order:
  /// z^2 / (f B) * sqrt(sigma_d^2 + q^2 / 12).
  [[nodiscard]] double ExpectedSigma(double z_m) const;
  /// Std of the blur depth error at z and |v_cam|: blur_ref_error_m at the
  /// reference point, times (z / z_ref)^2 (a disparity error), times the
  /// smear-rate ratio ((v / z) / (v_ref / z_ref))^blur_exponent.
  [[nodiscard]] double BlurError(double z_m, double v_cam_mps) const;
  /// Fraction of pixels lost to blur at depth z and |v_cam|.
  [[nodiscard]] double DropoutFraction(double z_m, double v_cam_mps) const;
  /// f B (px m).
  [[nodiscard]] double FocalBaseline() const { return fb_; }

 private:
  StereoParams p_;
  core::CameraIntrinsics K_;
  double fb_;
  // depth (m) of the quantised disparity k * disparity_quant_px for k below
  // the size, 0 where out of range (k = 0 included); empty without quantisation
  std::vector<float> z_of_step_;
};

}  // namespace asaa::sim
