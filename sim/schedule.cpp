#include "sim/schedule.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace asaa::sim {

namespace {
// non-integral rates: a step within this many ticks below a tick counts as on it
constexpr double kTickEps = 1e-6;

bool Integral(double x) { return x == std::round(x) && x < 1e12; }
}  // namespace

Ticker::Ticker(double rate_hz, double physics_hz, const std::string& name)
    : rate_hz_(rate_hz), physics_hz_(physics_hz) {
  if (!(physics_hz > 0.0) || !(rate_hz > 0.0) || rate_hz > physics_hz) {
    std::ostringstream msg;
    msg << name << " = " << rate_hz << ": expected a rate in (0, physics_hz = " << physics_hz
        << "]; a channel ticks at most once a physics step";
    throw std::invalid_argument(msg.str());
  }
  integral_ = Integral(rate_hz) && Integral(physics_hz);
  if (integral_) {
    num_ = static_cast<std::int64_t>(rate_hz);
    den_ = static_cast<std::int64_t>(physics_hz);
  }
}

std::int64_t Ticker::Count(std::int64_t step) const {
  if (step < 0) return 0;
  if (integral_) return step * num_ / den_ + 1;
  return static_cast<std::int64_t>(std::floor(static_cast<double>(step) * rate_hz_ / physics_hz_ + kTickEps)) + 1;
}

std::int64_t Ticker::StepOf(std::int64_t n) const {
  if (n <= 0) return 0;
  if (integral_) return (n * den_ + num_ - 1) / num_;
  auto s = static_cast<std::int64_t>(std::ceil(static_cast<double>(n) * physics_hz_ / rate_hz_));
  while (s > 0 && Count(s - 1) > n) --s;
  while (Count(s) <= n) ++s;
  return s;
}

std::int64_t Ticker::StepsToNext(std::int64_t step) const {
  const std::int64_t n = Count(step) - 1;
  return StepOf(n + 1) - StepOf(n);
}

std::int64_t Ticker::StepsSincePrevious(std::int64_t step) const {
  const std::int64_t n = Count(step) - 1;
  return n <= 0 ? 0 : StepOf(n) - StepOf(n - 1);
}

bool Ticker::Poll(std::int64_t step) {
  const std::int64_t c = Count(step);
  if (c <= polled_) return false;
  polled_ = c;
  return true;
}

Schedule::Schedule(const LoopRates& r)
    : dt_s(1.0 / r.physics_hz),
      image_delay_s(r.image_delay_s),
      detector_latency_s(r.detector_latency_s),
      camera(r.camera_hz, r.physics_hz, "rates.camera_hz"),
      detector(r.detector_hz, r.physics_hz, "rates.detector_hz"),
      pose(r.pose_hz, r.physics_hz, "rates.pose_hz"),
      autopilot(r.autopilot_hz, r.physics_hz, "rates.autopilot_hz"),
      encoder(r.encoder_hz, r.physics_hz, "rates.encoder_hz"),
      planner(r.planner_hz, r.physics_hz, "rates.planner_hz"),
      control(r.control_hz, r.physics_hz, "rates.control_hz"),
      servo(r.servo_hz, r.physics_hz, "rates.servo_hz"),
      pedestrians(r.pedestrian_hz, r.physics_hz, "rates.pedestrian_hz") {}

}  // namespace asaa::sim
