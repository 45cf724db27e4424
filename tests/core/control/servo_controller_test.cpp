#include "core/control/servo_controller.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

using ::asaa::core::kPi;

constexpr double kRateMax = 1.2;     // the gaze rate limit, Sec. IV-A (rad/s)
constexpr double kEncoderDeg = 0.088;  // the encoder step (deg)

// the hinge: the servo's inner velocity loop as a first-order lag (20 ms),
// encoder quantised to the resolution and read at 50 Hz
struct Hinge {
  double angle = 0.0, rate = 0.0;
  void Step(double rate_cmd, double dt) {
    rate += (rate_cmd - rate) * dt / 0.02;
    angle += rate * dt;
  }
  double Encoder(double res_rad) const { return std::round(angle / res_rad) * res_rad; }
};

struct Trace {
  double max_rate_cmd = 0.0;
  double final_angle = 0.0;
  double t_reach = -1.0;  // first time within 1 resolution step of the target
};

Trace Simulate(const ServoParams& P, double start, double target, double duration_s) {
  ServoController servo(P, kRateMax, kEncoderDeg);
  Hinge h;
  h.angle = start;
  const double res = DegToRad(kEncoderDeg);
  const double dt = 0.001;
  Trace tr;
  double cmd = 0.0;
  const double goal = std::clamp(target, P.angle_min_rad, P.angle_max_rad);
  for (int k = 0; k < static_cast<int>(duration_s / dt); ++k) {
    if (k % 20 == 0) {  // 50 Hz
      cmd = servo.Update(0.02, h.Encoder(res), target).rate_rad_s;
      tr.max_rate_cmd = std::max(tr.max_rate_cmd, std::abs(cmd));
    }
    h.Step(cmd, dt);
    if (tr.t_reach < 0.0 && std::abs(h.angle - goal) <= res) tr.t_reach = k * dt;
  }
  tr.final_angle = h.angle;
  return tr;
}

TEST(ServoController, ReachesTargetAtTheRateLimitAndSettlesWithinResolution) {
  ServoParams P;
  const double res = DegToRad(kEncoderDeg);
  const Trace tr = Simulate(P, 0.0, 2.0, 5.0);
  EXPECT_LE(tr.max_rate_cmd, kRateMax + 1e-12);
  EXPECT_DOUBLE_EQ(tr.max_rate_cmd, kRateMax);  // it does run at the limit
  // cruising at the limit: 2 rad at 1.2 rad/s takes 1.67 s, plus the tail
  ASSERT_GT(tr.t_reach, 0.0);
  EXPECT_GT(tr.t_reach, 2.0 / kRateMax);
  EXPECT_LT(tr.t_reach, 2.0 / kRateMax + 1.5);
  EXPECT_LE(std::abs(tr.final_angle - 2.0), res);
}

TEST(ServoController, NegativeTargetsAndSmallSteps) {
  ServoParams P;
  const double res = DegToRad(kEncoderDeg);
  for (double target : {-3.5, -0.3, 0.01, 1.0}) {
    const Trace tr = Simulate(P, 0.2, target, 6.0);
    EXPECT_LE(std::abs(tr.final_angle - target), res) << target;
    EXPECT_LE(tr.max_rate_cmd, kRateMax + 1e-12);
  }
}

TEST(ServoController, TargetClampedToCableLimits) {
  ServoParams P;
  const double res = DegToRad(kEncoderDeg);
  const Trace tr = Simulate(P, 3.0, 10.0, 5.0);
  EXPECT_LE(tr.final_angle, P.angle_max_rad + res);
  EXPECT_GE(tr.final_angle, P.angle_max_rad - res);
}

TEST(ServoController, NearestReachableRespectsLimits) {
  ServoParams P;  // limits +-(pi + pi/4)
  ServoController s(P, kRateMax, kEncoderDeg);
  // pi - 0.1 seen from -pi: equivalent -pi - 0.1 is inside and closer
  EXPECT_NEAR(s.NearestReachable(kPi - 0.1, -kPi), -kPi - 0.1, 1e-12);
  // from 0: the plain angle
  EXPECT_NEAR(s.NearestReachable(kPi - 0.1, 0.0), kPi - 0.1, 1e-12);
  // wrapping past the cable limit is not allowed: 3.8 rad -> only 3.8 - 2 pi inside
  EXPECT_NEAR(s.NearestReachable(3.8 + 2 * kPi, 3.9), 3.8, 1e-12);
  EXPECT_NEAR(s.NearestReachable(4.5, 3.9), 4.5 - 2 * kPi, 1e-12);
}

TEST(RateLimiter, StepsAtMostRateTimesDt) {
  RateLimiter r(1.2);
  r.Reset(0.0);
  double prev = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double v = r.Step(1.0, 0.01);
    EXPECT_LE(v - prev, 0.012 + 1e-15);
    prev = v;
  }
  EXPECT_DOUBLE_EQ(r.value(), 1.0);
  EXPECT_DOUBLE_EQ(r.Rate(), 0.0);
  EXPECT_THROW(RateLimiter(0.0), std::invalid_argument);
}

TEST(RateLimiter, AnglesGoTheShortWayRound) {
  RateLimiter r(1.2);
  r.Reset(3.0);
  // target -3.0 is 0.283 rad away across pi
  r.StepAngle(-3.0, 0.1);
  EXPECT_NEAR(r.value(), 3.12, 1e-12);
  EXPECT_NEAR(r.Rate(), 1.2, 1e-12);
  for (int k = 0; k < 10; ++k) r.StepAngle(-3.0, 0.1);
  EXPECT_NEAR(r.value(), -3.0, 1e-12);
}

}  // namespace
}  // namespace asaa::core
