#include "sim/sensors/depth_model.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <stdexcept>

namespace asaa::sim {

namespace {

// the per-pixel random stream: SplitMix64 (Steele, Lea and Flood 2014)
// seeded with one draw of the caller's rng per frame, so a frame costs the
// caller's generator one draw, not one per pixel; hands out the 32-bit
// halves of each 64-bit output, low half first
class Bits32 {
 public:
  explicit Bits32(uint64_t seed) : state_(seed) {}
  uint32_t Next() {
    if (have_high_) {
      have_high_ = false;
      return static_cast<uint32_t>(word_ >> 32);
    }
    state_ += 0x9E3779B97F4A7C15ULL;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    word_ = z ^ (z >> 31);
    have_high_ = true;
    return static_cast<uint32_t>(word_);
  }

 private:
  uint64_t state_;
  uint64_t word_ = 0;
  bool have_high_ = false;
};

// exact standard normal samples by the ziggurat method (Marsaglia and Tsang
// 2000, 256 layers, under exp(-x^2 / 2)): one 32-bit chunk gives the layer
// (8 bits), the sign (1 bit) and the position in the layer (23 bits); about
// 99% of samples are accepted at once, the rest go through the exact wedge
// test or the exact tail beyond r, drawing more chunks. Tables are ~5 kB.
class Ziggurat {
 public:
  Ziggurat() {
    const double m = 8388608.0;  // 2^23 positions per layer
    const double v = kArea;
    // x_[i]: right edge of layer i >= 1 (x_[255] = r, decreasing upwards);
    // x_[0]: width of the base strip, whose rectangle and tail beyond r hold area v
    x_[0] = v / std::exp(-0.5 * kR * kR);
    x_[255] = kR;
    f_[0] = 1.0;  // top of layer 1 (x = 0)
    f_[255] = std::exp(-0.5 * kR * kR);
    double xn = kR;
    for (int i = 254; i >= 1; --i) {
      xn = std::sqrt(-2.0 * std::log(v / xn + std::exp(-0.5 * xn * xn)));
      x_[static_cast<size_t>(i)] = xn;
      f_[static_cast<size_t>(i)] = std::exp(-0.5 * xn * xn);
    }
    // layer i >= 1: x in [0, x_i), y in [f(x_i), f(x_{i-1})] (layer 1: up
    // to f(0) = 1), fully under the curve for x < x_{i-1} (layer 1: nowhere);
    // the base strip: x in [0, x_[0]), its rectangle x < r
    for (size_t i = 0; i < 256; ++i) {
      w_[i] = x_[i] / m;
      const double inner = i == 0 ? kR : (i == 1 ? 0.0 : x_[i - 1]);
      k_[i] = static_cast<uint32_t>(std::floor(inner / x_[i] * m));  // conservative
    }
  }

  // inline, with the rare paths out of line on plain values, so that the
  // stream's state stays in registers in the caller's pixel loop
  double Sample(Bits32* bits) const {
    for (;;) {
      const uint32_t u = bits->Next();
      const uint32_t i = u & 0xffu, j = u >> 9;
      const double x = (static_cast<double>(j) + 0.5) * w_[i];
      if (j < k_[i]) return WithSign(x, u);  // ~99%
      if (i != 0) {
        if (InWedge(i, x, bits->Next())) return WithSign(x, u);
      } else if (x < kR) {
        return WithSign(x, u);  // the base rectangle's last cell
      } else {
        // the tail beyond r (Marsaglia 1964)
        for (;;) {
          const uint32_t a = bits->Next();
          const double xt = TailTry(a, bits->Next());
          if (xt >= 0.0) return WithSign(kR + xt, u);
        }
      }
    }
  }

 private:
  // uniform in (0, 1) from 32 bits
  static double Uniform(uint32_t v) { return (static_cast<double>(v) + 0.5) * (1.0 / 4294967296.0); }

  // x with the sign of bit 8 of u (no branch: the bit is a coin flip)
  static double WithSign(double x, uint32_t u) {
    uint64_t b;
    std::memcpy(&b, &x, sizeof(b));
    b ^= static_cast<uint64_t>(u & 0x100u) << 55;
    std::memcpy(&x, &b, sizeof(b));
    return x;
  }

  // layer i's wedge, x_{i-1} <= x < x_i: accept when a uniform height is under the curve
  [[gnu::noinline]] bool InWedge(uint32_t i, double x, uint32_t v) const {
    return f_[i] + Uniform(v) * (f_[i - 1] - f_[i]) < std::exp(-0.5 * x * x);
  }

  // one try at the tail's excess over r: >= 0 when accepted, -1 when not
  [[gnu::noinline]] static double TailTry(uint32_t a, uint32_t b) {
    const double xt = -std::log(Uniform(a)) / kR;
    const double yt = -std::log(Uniform(b));
    return yt + yt >= xt * xt ? xt : -1.0;
  }

  static constexpr double kR = 3.6541528853610088;   // start of the tail
  static constexpr double kArea = 4.92867323399e-3;  // area of each layer
  std::array<double, 256> x_{}, f_{}, w_{};
  std::array<uint32_t, 256> k_{};
};

const Ziggurat& Gaussian() {
  static const Ziggurat z;  // a constant, built once
  return z;
}

// std::round for t >= 0.5 without a call (doubles from 2^52 on are whole)
double Round(double t) {
  return t < 4503599627370496.0 ? static_cast<double>(static_cast<int64_t>(t + 0.5)) : t;
}

// quantised disparities above this many steps are converted by division
constexpr size_t kMaxTableSteps = 1u << 16;

}  // namespace

DepthModel::DepthModel(const StereoParams& params, const core::CameraIntrinsics& K)
    : p_(params), K_(K), fb_(K.fx * params.baseline_m) {
  if (!(fb_ > 0.0)) throw std::invalid_argument("depth model: need fx > 0 and baseline_m > 0");
  if (p_.max_depth_m <= p_.min_depth_m)
    throw std::invalid_argument("depth model: max_depth_m must exceed min_depth_m");
  // depth of every quantised disparity k q that can come out in range, 0 for
  // those that cannot (k = 0 included): a lookup instead of a division
  const double q = p_.disparity_quant_px;
  if (q > 0.0) {
    const double k_top = p_.min_depth_m > 0.0 ? fb_ / (q * p_.min_depth_m) + 2.0 : 1e300;
    const size_t steps = k_top < static_cast<double>(kMaxTableSteps)
                             ? static_cast<size_t>(k_top)
                             : kMaxTableSteps;
    z_of_step_.assign(steps, 0.0f);
    for (size_t k = 1; k < steps; ++k) {
      const double zm = fb_ / (static_cast<double>(k) * q);
      if (zm >= p_.min_depth_m && zm <= p_.max_depth_m) z_of_step_[k] = static_cast<float>(zm);
    }
  }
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

namespace {

// what the pixel loop reads, fixed for a frame
struct PixelLoop {
  const float* depth;
  float* out;
  size_t n;
  double z_min, z_lo, z_hi, fb, sd, q, inv_q, t_table;
  const float* z_of_step;
  uint64_t drop_threshold;
};

// the pixel loop, compiled once per combination of the frame-constant
// switches (dropout, noise, quantisation) so that none is tested per pixel;
// the same operations in the same order as with the tests
template <bool kDrop, bool kNoise, bool kQuant>
void NoisyPixels(const PixelLoop& a, const Ziggurat& gauss, Bits32* bits_in) {
  Bits32 bits = *bits_in;  // a local copy stays in registers
  for (size_t i = 0; i < a.n; ++i) {
    a.out[i] = 0.0f;
    // no return (sky) or out of range: no depth and no random numbers drawn
    const double z = a.depth[i];
    if (!(z >= a.z_min && z <= a.z_hi)) continue;
    if (kDrop && bits.Next() < a.drop_threshold) continue;
    double d = a.fb / z;
    if (kNoise) d += a.sd * gauss.Sample(&bits);
    if (kQuant) {
      // round to the nearest step (halves away from zero); 0 steps: no depth
      const double t = d * a.inv_q;
      if (!(t >= 0.5)) continue;
      if (t < a.t_table) {
        a.out[i] = a.z_of_step[static_cast<int64_t>(t + 0.5)];
        continue;
      }
      d = Round(t) * a.q;
    }
    if (!(d > 0.0)) continue;
    const double zm = a.fb / d;
    if (zm < a.z_lo || zm > a.z_hi) continue;
    a.out[i] = static_cast<float>(zm);
  }
  *bits_in = bits;
}

}  // namespace

void DepthModel::Apply(const DepthIdFrame& truth, double v_cam_rot_rad_s, std::mt19937_64* rng,
                       std::vector<float>* depth_out) const {
  const size_t n = truth.depth_m.size();
  depth_out->resize(n);
  const double w = std::abs(v_cam_rot_rad_s);
  // with rotation only, the smear rate |v_cam| / z = |omega| is the same for
  // every pixel: so is the dropout fraction, and the blur disparity error.
  const double dropout = DropoutFraction(1.0, w);
  const double blur_d = fb_ * BlurError(1.0, w);  // disparity std (px), z-independent
  PixelLoop a{};
  a.depth = truth.depth_m.data();
  a.out = depth_out->data();
  a.n = n;
  a.sd = std::sqrt(p_.disparity_sigma_px * p_.disparity_sigma_px + blur_d * blur_d);
  a.q = p_.disparity_quant_px;
  a.inv_q = a.q > 0.0 ? 1.0 / a.q : 0.0;
  a.fb = fb_;
  a.z_hi = p_.max_depth_m;
  a.z_lo = p_.min_depth_m;
  // z >= z_min: a return (z > 0) at or beyond min_depth_m (which may be 0)
  a.z_min = std::max(a.z_lo, std::numeric_limits<double>::denorm_min());
  a.z_of_step = z_of_step_.data();
  a.t_table = static_cast<double>(z_of_step_.size()) - 0.5;  // table ends
  a.drop_threshold = static_cast<uint64_t>(std::llround(dropout * 4294967296.0));
  const Ziggurat& gauss = Gaussian();
  Bits32 bits((*rng)());
  const int kind = (a.drop_threshold > 0 ? 4 : 0) | (a.sd > 0.0 ? 2 : 0) | (a.q > 0.0 ? 1 : 0);
  switch (kind) {
    case 0: NoisyPixels<false, false, false>(a, gauss, &bits); break;
    case 1: NoisyPixels<false, false, true>(a, gauss, &bits); break;
    case 2: NoisyPixels<false, true, false>(a, gauss, &bits); break;
    case 3: NoisyPixels<false, true, true>(a, gauss, &bits); break;
    case 4: NoisyPixels<true, false, false>(a, gauss, &bits); break;
    case 5: NoisyPixels<true, false, true>(a, gauss, &bits); break;
    case 6: NoisyPixels<true, true, false>(a, gauss, &bits); break;
    default: NoisyPixels<true, true, true>(a, gauss, &bits); break;
  }
}

}  // namespace asaa::sim
