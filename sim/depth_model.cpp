#include "sim/depth_model.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asaa::sim {

DepthModel::DepthModel(const StereoParams& params, const core::CameraIntrinsics& K)
    : p_(params), K_(K), fb_(K.fx * params.baseline_m) {
  if (!(fb_ > 0.0)) throw std::invalid_argument("depth model: need fx > 0 and baseline_m > 0");
  if (p_.max_depth_m <= p_.min_depth_m)
    throw std::invalid_argument("depth model: max_depth_m must exceed min_depth_m");
}

double DepthModel::ExpectedSigma(double z_m) const {
  const double q = p_.disparity_quant_px;
  const double sd = std::sqrt(p_.disparity_sigma_px * p_.disparity_sigma_px + q * q / 12.0);
  return z_m * z_m / fb_ * sd;
}

double DepthModel::BlurError(double z_m, double v_cam_mps) const {
  if (!(z_m > 0.0)) return 0.0;
  const double zr = p_.blur_ref_depth_m;
  const double smear_ratio = (std::abs(v_cam_mps) / z_m) / (p_.blur_ref_speed_mps / zr);
  if (smear_ratio <= 0.0) return 0.0;
  return p_.blur_ref_error_m * (z_m / zr) * (z_m / zr) * std::pow(smear_ratio, p_.blur_exponent);
}

double DepthModel::DropoutFraction(double z_m, double v_cam_mps) const {
  if (!(z_m > 0.0)) return 0.0;
  const double smear_ratio =
      (std::abs(v_cam_mps) / z_m) / (p_.blur_ref_speed_mps / p_.blur_ref_depth_m);
  const double f = p_.blur_dropout_gain * (smear_ratio - p_.blur_dropout_start);
  return std::clamp(f, 0.0, p_.blur_dropout_max);
}

void DepthModel::Apply(const DepthIdFrame& truth, double v_cam_rot_rad_s, std::mt19937_64* rng,
                       std::vector<float>* depth_out) const {
  const size_t n = truth.depth_m.size();
  depth_out->assign(n, 0.0f);
  const double w = std::abs(v_cam_rot_rad_s);
  // with rotation only, the smear rate |v_cam| / z = |omega| is the same for
  // every pixel: so is the dropout fraction, and the blur disparity error.
  const double dropout = DropoutFraction(1.0, w);
  const double blur_d = fb_ * BlurError(1.0, w);  // disparity std (px), z-independent
  const double sd = std::sqrt(p_.disparity_sigma_px * p_.disparity_sigma_px + blur_d * blur_d);
  const double q = p_.disparity_quant_px;
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  for (size_t i = 0; i < n; ++i) {
    const double z = truth.depth_m[i];
    if (!(z > 0.0) || z < p_.min_depth_m || z > p_.max_depth_m) continue;
    if (dropout > 0.0 && unif(*rng) < dropout) continue;
    double d = fb_ / z;
    if (sd > 0.0) d += sd * gauss(*rng);
    if (q > 0.0) d = std::round(d / q) * q;
    if (!(d > 0.0)) continue;
    const double zm = fb_ / d;
    if (zm < p_.min_depth_m || zm > p_.max_depth_m) continue;
    (*depth_out)[i] = static_cast<float>(zm);
  }
}

}  // namespace asaa::sim
