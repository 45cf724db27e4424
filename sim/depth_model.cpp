#include "sim/depth_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <stdexcept>

namespace asaa::sim {

namespace {

// inverse of the standard normal CDF (Acklam's rational approximation, then
// one Halley step on erfc): used only to build the sampling table
double InverseNormalCdf(double p) {
  static constexpr double a[6] = {-3.969683028665376e+01, 2.209460984245205e+02,
                                  -2.759285104469687e+02, 1.383577518672690e+02,
                                  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[5] = {-5.447609879822406e+01, 1.615858368580409e+02,
                                  -1.556989798598866e+02, 6.680131188771972e+01,
                                  -1.328068155288572e+01};
  static constexpr double c[6] = {-7.784894002430293e-03, -3.223964580411365e-01,
                                  -2.400758277161838e+00, -2.549732539343734e+00,
                                  4.374664141464968e+00, 2.938163982698783e+00};
  static constexpr double d[4] = {7.784695709041462e-03, 3.224671290700398e-01,
                                  2.445134137142996e+00, 3.754408661907416e+00};
  double x;
  if (p < 0.02425) {
    const double q = std::sqrt(-2 * std::log(p));
    x = (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else if (p > 1 - 0.02425) {
    const double q = std::sqrt(-2 * std::log(1 - p));
    x = -(((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
        ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1);
  } else {
    const double q = p - 0.5, r = q * q;
    x = (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
        (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1);
  }
  const double e = 0.5 * std::erfc(-x / std::sqrt(2.0)) - p;
  const double u = e * std::sqrt(2 * 3.14159265358979323846) * std::exp(x * x / 2);
  return x - u / (1 + x * u / 2);
}

// fast standard normal samples for per-pixel noise: 16 random bits index the
// quantiles of 65536 equiprobable bins (tails cut at 4.3 sigma, variance
// 0.9996), four samples per 64-bit draw; deterministic given the rng
class NormalTable {
 public:
  NormalTable() : t_(65536) {
    for (size_t i = 0; i < t_.size(); ++i)
      t_[i] = static_cast<float>(InverseNormalCdf((static_cast<double>(i) + 0.5) / 65536.0));
  }
  [[nodiscard]] float operator[](uint32_t i) const { return t_[i & 0xffffu]; }

 private:
  std::vector<float> t_;
};

const NormalTable& Table() {
  static const NormalTable table;  // a constant, built once
  return table;
}

// hands out 16-bit chunks of 64-bit draws
class Bits16 {
 public:
  explicit Bits16(std::mt19937_64* rng) : rng_(rng) {}
  uint32_t Next() {
    if (left_ == 0) {
      word_ = (*rng_)();
      left_ = 4;
    }
    const auto v = static_cast<uint32_t>(word_ & 0xffffu);
    word_ >>= 16;
    --left_;
    return v;
  }

 private:
  std::mt19937_64* rng_;
  uint64_t word_ = 0;
  int left_ = 0;
};

}  // namespace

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
  const NormalTable& gauss = Table();
  Bits16 bits(rng);
  const auto drop_threshold = static_cast<uint32_t>(std::lround(dropout * 65536.0));
  for (size_t i = 0; i < n; ++i) {
    const double z = truth.depth_m[i];
    if (!(z > 0.0) || z < p_.min_depth_m || z > p_.max_depth_m) continue;
    if (drop_threshold > 0 && bits.Next() < drop_threshold) continue;
    double d = fb_ / z;
    if (sd > 0.0) d += sd * static_cast<double>(gauss[bits.Next()]);
    if (q > 0.0) d = std::round(d / q) * q;
    if (!(d > 0.0)) continue;
    const double zm = fb_ / d;
    if (zm < p_.min_depth_m || zm > p_.max_depth_m) continue;
    (*depth_out)[i] = static_cast<float>(zm);
  }
}

}  // namespace asaa::sim
