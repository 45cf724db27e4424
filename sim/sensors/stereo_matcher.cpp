#include "sim/sensors/stereo_matcher.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/calib3d.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

namespace asaa::sim {

Eigen::Isometry3d RightCameraPose(const Eigen::Isometry3d& T_WC_left, double baseline_m) {
  return T_WC_left * Eigen::Translation3d(0.0, -baseline_m, 0.0);
}

struct StereoMatcher::Impl {
  cv::Ptr<cv::StereoSGBM> sgbm;
  cv::Mat gray_l, gray_r, disp;
};

StereoMatcher::StereoMatcher(const StereoParams& params, const core::CameraIntrinsics& K)
    : impl_(std::make_unique<Impl>()), p_(params), K_(K), num_disp_(params.sgbm_num_disparities) {
  const double fb = K.fx * params.baseline_m;
  if (!(fb > 0.0)) throw std::invalid_argument("stereo matcher: need fx > 0 and baseline_m > 0");
  if (num_disp_ <= 0) {
    const double d_max = fb / std::max(params.min_depth_m, 0.05);
    num_disp_ = 16 * static_cast<int>(std::ceil(d_max / 16.0));
  }
  num_disp_ = std::clamp(16 * ((num_disp_ + 15) / 16), 16, 16 * (K.width / 16 > 1 ? K.width / 16 - 1 : 1));
  const int bs = params.sgbm_block_size | 1;
  const int cn = 1;
  impl_->sgbm = cv::StereoSGBM::create(0, num_disp_, bs, 8 * cn * bs * bs, 32 * cn * bs * bs,
                                       /*disp12MaxDiff=*/1, /*preFilterCap=*/31,
                                       /*uniquenessRatio=*/10, /*speckleWindowSize=*/50,
                                       /*speckleRange=*/2, cv::StereoSGBM::MODE_SGBM);
}

StereoMatcher::~StereoMatcher() = default;

void StereoMatcher::Compute(const std::vector<uint8_t>& left_rgb,
                            const std::vector<uint8_t>& right_rgb, std::vector<float>* depth_out) {
  const int w = K_.width, h = K_.height;
  const size_t n = static_cast<size_t>(w) * h;
  if (left_rgb.size() != 3 * n || right_rgb.size() != 3 * n)
    throw std::invalid_argument("stereo matcher: images must be width x height x 3");
  const cv::Mat l(h, w, CV_8UC3, const_cast<uint8_t*>(left_rgb.data()));
  const cv::Mat r(h, w, CV_8UC3, const_cast<uint8_t*>(right_rgb.data()));
  cv::cvtColor(l, impl_->gray_l, cv::COLOR_RGB2GRAY);
  cv::cvtColor(r, impl_->gray_r, cv::COLOR_RGB2GRAY);
  impl_->sgbm->compute(impl_->gray_l, impl_->gray_r, impl_->disp);  // CV_16S, 4 fractional bits
  const double fb = K_.fx * p_.baseline_m;
  depth_out->assign(n, 0.0f);
  for (int v = 0; v < h; ++v) {
    const int16_t* row = impl_->disp.ptr<int16_t>(v);
    for (int u = 0; u < w; ++u) {
      if (row[u] <= 0) continue;
      const double z = fb / (row[u] / 16.0);
      if (z < p_.min_depth_m || z > p_.max_depth_m) continue;
      (*depth_out)[static_cast<size_t>(v) * w + u] = static_cast<float>(z);
    }
  }
}

}  // namespace asaa::sim
