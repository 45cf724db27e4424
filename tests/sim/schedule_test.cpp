// The loop's schedule: ticks on whole physics steps at exact average rates.
#include "sim/schedule.hpp"

#include <cmath>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::sim {
namespace {

std::vector<std::int64_t> TickSteps(const Ticker& t, std::int64_t steps) {
  std::vector<std::int64_t> out;
  for (std::int64_t s = 0; s < steps; ++s) {
    if (t.At(s)) out.push_back(s);
  }
  return out;
}

TEST(Ticker, DividingRateTicksEveryPeriod) {
  const Ticker t(250.0, 1000.0, "rates.control_hz");
  for (std::int64_t s = 0; s < 10000; ++s) {
    EXPECT_EQ(t.At(s), s % 4 == 0) << s;
    EXPECT_EQ(t.StepsToNext(s), 4);
  }
  EXPECT_EQ(t.StepsSincePrevious(0), 0);
  EXPECT_EQ(t.StepsSincePrevious(4), 4);
}

TEST(Ticker, ThirtyHertzAtOneKilohertzKeepsTheExactRate) {
  const Ticker t(30.0, 1000.0, "rates.camera_hz");
  const std::vector<std::int64_t> first(TickSteps(t, 201));
  EXPECT_EQ(first, (std::vector<std::int64_t>{0, 34, 67, 100, 134, 167, 200}));
  // tick n is the first step at or after n / 30 s: no drift over an hour
  for (std::int64_t n : {1LL, 2LL, 3LL, 29LL, 30LL, 1000LL, 108000LL}) {
    const std::int64_t s = t.StepOf(n);
    EXPECT_GE(s * 30, n * 1000) << n;
    EXPECT_LT((s - 1) * 30, n * 1000) << n;
    EXPECT_TRUE(t.At(s));
    EXPECT_EQ(t.Count(s), n + 1);
  }
  EXPECT_EQ(t.Count(3600 * 1000 - 1), 108000);  // 30 Hz for an hour
}

TEST(Ticker, NonIntegralRateMatchesTheTimeRule) {
  // the rule in seconds: the n-th tick at the first step with s dt >= n / f
  const double f = 29.97, P = 1000.0;
  const Ticker t(f, P, "video.fps");
  std::int64_t n = 0;
  for (std::int64_t s = 0; s < 20000; ++s) {
    const bool due = static_cast<double>(s) / P + 1e-9 >= static_cast<double>(n) / f;
    EXPECT_EQ(t.At(s), due) << s;
    if (due) {
      EXPECT_EQ(t.StepOf(n), s);
      ++n;
    }
  }
}

TEST(Ticker, PollAnswersMissedTicksOnce) {
  // the detector (15 Hz) looked at only on the camera's frames (30 Hz)
  const Ticker cam(30.0, 1000.0, "rates.camera_hz");
  Ticker det(15.0, 1000.0, "rates.detector_hz");
  std::vector<std::int64_t> fired;
  for (std::int64_t s = 0; s < 400; ++s) {
    if (cam.At(s) && det.Poll(s)) fired.push_back(s);
  }
  EXPECT_EQ(fired, (std::vector<std::int64_t>{0, 67, 134, 200, 267, 334}));
  // looked at rarely: one answer per look, however many ticks fell between
  Ticker fast(100.0, 1000.0, "x");
  EXPECT_TRUE(fast.Poll(0));
  EXPECT_FALSE(fast.Poll(5));
  EXPECT_TRUE(fast.Poll(95));
  EXPECT_FALSE(fast.Poll(99));
  EXPECT_TRUE(fast.Poll(100));
}

TEST(Ticker, BackwardAndForwardPeriodsCoverTheRun) {
  // the periods a held command (forward) or a catch-up (backward) spans add up
  // to the run: nothing is integrated twice or skipped
  const Ticker t(30.0, 1000.0, "rates.camera_hz");
  std::int64_t forward = 0, backward = 0, last = 0;
  for (std::int64_t s = 0; s <= 3000; ++s) {
    if (!t.At(s)) continue;
    backward += t.StepsSincePrevious(s);
    forward += t.StepsToNext(s);
    last = s;
  }
  EXPECT_EQ(last, 3000);
  EXPECT_EQ(backward, 3000);
  EXPECT_EQ(forward, 3000 + t.StepsToNext(3000));
}

TEST(Ticker, RateAbovePhysicsIsAnErrorNamingTheKey) {
  try {
    const Ticker t(2000.0, 1000.0, "rates.control_hz");
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_EQ(std::string(e.what()),
              "rates.control_hz = 2000: expected a rate in (0, physics_hz = 1000]; a channel "
              "ticks at most once a physics step");
  }
  EXPECT_THROW(Ticker(0.0, 1000.0, "rates.pose_hz"), std::invalid_argument);
}

TEST(Schedule, DefaultRatesAreTheLoopsChannels) {
  const Schedule s{LoopRates{}};
  EXPECT_EQ(s.dt_s, 1.0 / 1000.0);
  EXPECT_EQ(s.camera.rate_hz(), 30.0);
  EXPECT_EQ(s.pedestrians.StepsToNext(0), 10);
  EXPECT_EQ(s.planner.StepsToNext(0), 50);
  EXPECT_EQ(s.servo.StepsToNext(0), 10);
  EXPECT_EQ(s.autopilot.StepsToNext(0), 2);
}

}  // namespace
}  // namespace asaa::sim
