#include "sim/sensors/depth_model.hpp"
#include "core/units.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;

DepthIdFrame Flat(int w, int h, float z) {
  DepthIdFrame f;
  f.width = w;
  f.height = h;
  f.depth_m.assign(static_cast<size_t>(w) * h, z);
  f.instance.assign(static_cast<size_t>(w) * h, kInstanceGround);
  return f;
}

struct Stats {
  double mean = 0, std = 0, rms = 0;
  size_t n = 0, total = 0;
};

Stats ErrorStats(const DepthModel& m, double z, double omega, int frames, std::mt19937_64* rng) {
  const DepthIdFrame f = Flat(320, 240, static_cast<float>(z));
  std::vector<float> out;
  double s = 0, s2 = 0;
  Stats st;
  for (int k = 0; k < frames; ++k) {
    m.Apply(f, omega, rng, &out);
    for (float d : out) {
      ++st.total;
      if (!(d > 0)) continue;
      const double e = d - static_cast<double>(static_cast<float>(z));
      s += e;
      s2 += e * e;
      ++st.n;
    }
  }
  st.mean = s / st.n;
  st.rms = std::sqrt(s2 / st.n);
  st.std = std::sqrt(s2 / st.n - st.mean * st.mean);
  return st;
}

const core::CameraIntrinsics kK = core::CameraIntrinsics::FromFov(320, 240, core::DegToRad(80.0));

TEST(DepthModel, NoiseMeanAndStdFollowTheFormulaAt2_4_8m) {
  StereoParams p;
  DepthModel m(p, kK);
  std::mt19937_64 rng(42);
  for (double z : {2.0, 4.0, 8.0}) {
    const Stats st = ErrorStats(m, z, 0.0, 4, &rng);
    EXPECT_GT(st.n, st.total * 99 / 100) << z;
    EXPECT_LT(std::abs(st.mean), 0.01) << "z " << z;
    EXPECT_NEAR(st.std, m.ExpectedSigma(z), 0.1 * m.ExpectedSigma(z)) << "z " << z;
  }
  // grows as z^2
  EXPECT_NEAR(m.ExpectedSigma(8.0) / m.ExpectedSigma(2.0), 16.0, 1e-9);
}

TEST(DepthModel, DisparityNoiseIsNormalIncludingTheTails) {
  // no quantisation, no blur: the disparity error f B / z_meas - f B / z is
  // N(0, sigma^2); about a million samples, every bound above 4 standard errors
  StereoParams p;
  p.disparity_sigma_px = 0.5;
  p.disparity_quant_px = 0.0;
  DepthModel m(p, kK);
  const double fb = m.FocalBaseline(), sigma = p.disparity_sigma_px;
  const DepthIdFrame f = Flat(320, 240, 2.0f);
  const double d_true = fb / static_cast<double>(2.0f);
  std::mt19937_64 rng(11);
  std::vector<float> out;
  double s1 = 0, s2 = 0, s4 = 0;
  long n = 0, beyond2 = 0, beyond3 = 0, beyond39 = 0;
  for (int k = 0; k < 13; ++k) {
    m.Apply(f, 0.0, &rng, &out);
    for (float z : out) {
      ASSERT_GT(z, 0.0f);  // the range is wide enough for every sample
      const double x = (fb / static_cast<double>(z) - d_true) / sigma;
      s1 += x;
      s2 += x * x;
      s4 += x * x * x * x;
      ++n;
      beyond2 += std::abs(x) > 2.0;
      beyond3 += std::abs(x) > 3.0;
      beyond39 += std::abs(x) > 3.9;
    }
  }
  const double N = static_cast<double>(n);
  EXPECT_NEAR(s1 / N, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(s2 / N), 1.0, 0.004);
  EXPECT_NEAR(s4 / N / ((s2 / N) * (s2 / N)), 3.0, 0.03);  // kurtosis
  EXPECT_NEAR(beyond2 / N, 0.0455, 0.0015);
  EXPECT_NEAR(beyond3 / N, 0.0027, 0.0003);
  EXPECT_NEAR(beyond39 / N, 9.6e-5, 4.5e-5);  // the tails are not cut
}

TEST(DepthModel, BlurErrorIsCalibratedToThePaperPoint) {
  StereoParams p;
  p.disparity_sigma_px = 0.0;
  p.disparity_quant_px = 0.0;
  DepthModel m(p, kK);
  EXPECT_NEAR(m.BlurError(3.0, 4.5), 0.2, 1e-12);
  std::mt19937_64 rng(7);
  // |v_cam| = d omega (eq:relative velocity): 4.5 m/s at 3 m is 1.5 rad/s
  const Stats st = ErrorStats(m, 3.0, 1.5, 2, &rng);
  EXPECT_NEAR(st.rms, 0.2, 0.02);
  EXPECT_EQ(st.n, st.total);  // no dropouts at the calibration point
  // growing beyond, with dropouts
  const Stats fast = ErrorStats(m, 3.0, 3.0, 1, &rng);
  EXPECT_GT(fast.rms, 0.4);
  EXPECT_LT(fast.n, fast.total * 7 / 10);
  EXPECT_GT(m.BlurError(3.0, 6.0), m.BlurError(3.0, 4.5));
  EXPECT_EQ(m.BlurError(3.0, 0.0), 0.0);
}

TEST(DepthModel, TotalErrorCombinesNoiseAndBlur) {
  StereoParams p;
  DepthModel m(p, kK);
  std::mt19937_64 rng(9);
  const Stats st = ErrorStats(m, 3.0, 1.5, 2, &rng);
  const double expected = std::hypot(m.ExpectedSigma(3.0), m.BlurError(3.0, 4.5));
  EXPECT_NEAR(st.rms, expected, 0.1 * expected);
}

TEST(DepthModel, NoDepthOutsideTheStereoRange) {
  StereoParams p;
  DepthModel m(p, kK);
  std::mt19937_64 rng(1);
  std::vector<float> out;
  DepthIdFrame f = Flat(32, 24, 12.0f);
  f.depth_m[0] = 0.2f;
  f.depth_m[1] = 0.0f;  // sky
  f.depth_m[2] = 5.0f;
  m.Apply(f, 0.0, &rng, &out);
  for (size_t i = 0; i < out.size(); ++i) {
    if (i == 2) {
      EXPECT_NEAR(out[i], 5.0, 0.5);
    } else {
      EXPECT_EQ(out[i], 0.0f) << i;
    }
  }
}

TEST(DepthModel, DeterministicGivenTheSeed) {
  StereoParams p;
  DepthModel m(p, kK);
  const DepthIdFrame f = Flat(64, 48, 4.0f);
  std::vector<float> a, b;
  std::mt19937_64 r1(5), r2(5);
  m.Apply(f, 1.0, &r1, &a);
  m.Apply(f, 1.0, &r2, &b);
  EXPECT_EQ(a, b);
}

}  // namespace
}  // namespace asaa::sim
