#include "core/control/flight_controller.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

namespace asaa::core {
namespace {

using ::asaa::core::kPi;

// a tiny rigid-body quadrotor: rotor thrust k w^2, drag torque, first-order
// motor lag, explicit integration at 1 kHz (no ODE library in core tests)
struct TinyQuad {
  VehicleParams v;
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), vel = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  Eigen::Vector3d w = Eigen::Vector3d::Zero();
  std::array<double, 4> omega{};

  explicit TinyQuad(const VehicleParams& vp) : v(vp) { omega.fill(v.HoverOmega()); }

  void Step(const RotorCommand& cmd, double dt) {
    Eigen::Vector3d F_B = Eigen::Vector3d::Zero(), tau_B = Eigen::Vector3d::Zero();
    for (int i = 0; i < 4; ++i) {
      const double target = std::clamp(cmd.omega_rad_s[i], 0.0, v.omega_max_rad_s);
      const double tau_m = target > omega[i] ? v.tau_up_s : v.tau_down_s;
      omega[i] += (target - omega[i]) * dt / tau_m;
      const double f = v.k_thrust * omega[i] * omega[i];
      const Eigen::Vector3d r(v.rotor_x_m[i], v.rotor_y_m[i], v.rotor_height_m);
      F_B.z() += f;
      tau_B += r.cross(Eigen::Vector3d(0, 0, f));
      tau_B.z() += -v.rotor_dir[i] * v.k_moment * f;
    }
    const Eigen::Matrix3d R = q.toRotationMatrix();
    const Eigen::Vector3d drag_B = -v.linear_drag.cwiseProduct(R.transpose() * vel);
    const Eigen::Vector3d acc = (R * (F_B + drag_B)) / v.mass_kg - Eigen::Vector3d(0, 0, 9.81);
    const Eigen::Vector3d J = v.inertia_kgm2;
    const Eigen::Vector3d wdot = (tau_B - w.cross(J.cwiseProduct(w))).cwiseQuotient(J);
    vel += acc * dt;
    p += vel * dt;
    w += wdot * dt;
    const double a = w.norm() * dt;
    if (a > 0.0) q = (q * Eigen::Quaterniond(Eigen::AngleAxisd(a, w.normalized()))).normalized();
  }
  PoseStamped State(double t) const {
    PoseStamped s;
    s.stamp_s = t;
    s.p_WB = p;
    s.q_WB = q;
    s.v_WB = vel;
    s.w_B = w;
    return s;
  }
  double Yaw() const {
    const Eigen::Vector3d x = q * Eigen::Vector3d::UnitX();
    return std::atan2(x.y(), x.x());
  }
};

// run the loop: physics at 1 kHz, control at 250 Hz; calls probe each control step
template <typename Probe>
void RunLoop(TinyQuad* quad, FlightController* fc, const FlightSetpoint& sp, double duration_s,
         Probe probe) {
  const double dt = 0.001;
  const int n = static_cast<int>(std::lround(duration_s / dt));
  RotorCommand cmd;
  cmd.omega_rad_s.fill(quad->v.HoverOmega());
  for (int k = 0; k < n; ++k) {
    if (k % 4 == 0) {
      cmd = fc->Update(0.004, quad->State(k * dt), sp);
      probe(k * dt);
    }
    quad->Step(cmd, dt);
  }
}

TEST(FlightController, HoverHolds) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.5);
  FlightSetpoint sp;
  sp.p_W = quad.p;
  double max_err = 0.0;
  RunLoop(&quad, &fc, sp, 10.0, [&](double) { max_err = std::max(max_err, (quad.p - sp.p_W).norm()); });
  EXPECT_LT(max_err, 0.01);
  EXPECT_LT(quad.w.norm(), 1e-3);
  EXPECT_FALSE(fc.debug().mix.saturated);
  // hover thrust equals the weight
  EXPECT_NEAR(fc.debug().mix.achieved[0], v.mass_kg * 9.81, 0.05);
}

TEST(FlightController, HorizontalStepConvergesWithoutLargeOvershoot) {
  VehicleParams v;
  FlightControllerParams P;
  FlightController fc(P, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.5);
  FlightSetpoint sp;
  sp.p_W = Eigen::Vector3d(2.0, 0, 1.5);
  double x_max = 0.0, z_dev = 0.0, tilt_max = 0.0;
  RunLoop(&quad, &fc, sp, 8.0, [&](double) {
    x_max = std::max(x_max, quad.p.x());
    z_dev = std::max(z_dev, std::abs(quad.p.z() - 1.5));
    const Eigen::Vector3d zb = fc.debug().thrust_W.normalized();
    tilt_max = std::max(tilt_max, std::acos(std::clamp(zb.z(), -1.0, 1.0)));
  });
  EXPECT_LT((quad.p - sp.p_W).norm(), 0.03);
  EXPECT_LT(x_max, 2.0 + 0.2);    // overshoot below 10 % of the step
  EXPECT_LT(z_dev, 0.15);          // altitude held while translating
  EXPECT_LE(tilt_max, DegToRad(P.tilt_max_deg) + 1e-9);
}

TEST(FlightController, VerticalStepConverges) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.0);
  FlightSetpoint sp;
  sp.p_W = Eigen::Vector3d(0, 0, 2.0);
  double z_max = 0.0;
  RunLoop(&quad, &fc, sp, 6.0, [&](double) { z_max = std::max(z_max, quad.p.z()); });
  EXPECT_LT((quad.p - sp.p_W).norm(), 0.03);
  EXPECT_LT(z_max, 2.0 + 0.1);
}

TEST(FlightController, YawStepConvergesAndHoldsPosition) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.5);
  FlightSetpoint sp;
  sp.p_W = quad.p;
  sp.yaw_rad = 1.0;
  double pos_dev = 0.0;
  RunLoop(&quad, &fc, sp, 6.0, [&](double) { pos_dev = std::max(pos_dev, (quad.p - sp.p_W).norm()); });
  EXPECT_NEAR(quad.Yaw(), 1.0, 0.02);
  EXPECT_LT(pos_dev, 0.1);
}

TEST(FlightController, TracksAMovingSetpoint) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.5);
  quad.vel = Eigen::Vector3d(1.5, 0, 0);
  // constant-velocity setpoint with feed-forward
  const double dt = 0.001;
  RotorCommand cmd;
  cmd.omega_rad_s.fill(v.HoverOmega());
  double err_max_late = 0.0;
  for (int k = 0; k < 6000; ++k) {
    const double t = k * dt;
    FlightSetpoint sp;
    sp.p_W = Eigen::Vector3d(1.5 * t, 0, 1.5);
    sp.v_W = Eigen::Vector3d(1.5, 0, 0);
    if (k % 4 == 0) cmd = fc.Update(0.004, quad.State(t), sp);
    quad.Step(cmd, dt);
    if (t > 4.5) err_max_late = std::max(err_max_late, (quad.p - sp.p_W).norm());
  }
  EXPECT_LT(err_max_late, 0.05);  // the integrator takes up the drag
}

// the coupling the paper argues about: yawing at the gaze rate limit while
// flying costs tracking accuracy (yaw torque comes from rotor drag and is mixed last)
double TrackingErrorWhileYawing(double yaw_rate) {
  VehicleParams v;
  FlightController fc(FlightControllerParams{}, v);
  TinyQuad quad(v);
  quad.p = Eigen::Vector3d(0, 0, 1.5);
  quad.vel = Eigen::Vector3d(0.9, 0.8, 0);  // on the weave from the start
  const double dt = 0.001;
  RotorCommand cmd;
  cmd.omega_rad_s.fill(v.HoverOmega());
  double err = 0.0;
  for (int k = 0; k < 5000; ++k) {
    const double t = k * dt;
    FlightSetpoint sp;
    // a lateral weave with acceleration feed-forward
    sp.p_W = Eigen::Vector3d(0.6 * std::sin(1.5 * t), 0.4 * std::sin(2.0 * t), 1.5);
    sp.v_W = Eigen::Vector3d(0.9 * std::cos(1.5 * t), 0.8 * std::cos(2.0 * t), 0);
    sp.a_W = Eigen::Vector3d(-1.35 * std::sin(1.5 * t), -1.6 * std::sin(2.0 * t), 0);
    // yaw back and forth at the rate limit
    const double period = 2.0;
    const double ph = std::fmod(t, period) / period;
    sp.yaw_rate_rad_s = ph < 0.5 ? yaw_rate : -yaw_rate;
    sp.yaw_rad = yaw_rate * period * (ph < 0.5 ? ph : 1.0 - ph);
    if (k % 4 == 0) cmd = fc.Update(0.004, quad.State(t), sp);
    quad.Step(cmd, dt);
    if (t > 1.0) err = std::max(err, (quad.p - sp.p_W).norm());
  }
  return err;
}

TEST(FlightController, YawingWhileFlyingCostsTracking) {
  const double still = TrackingErrorWhileYawing(0.0);
  const double yawing = TrackingErrorWhileYawing(1.2);
  EXPECT_LT(still, 0.2);  // the lag of the cascade on a 2 rad/s weave
  EXPECT_GT(yawing, still);
  EXPECT_LT(yawing, 0.5);  // but it stays controlled
}

TEST(FlightController, AttitudeRatesPrioritiseTilt) {
  FlightControllerParams P;
  FlightController fc(P, VehicleParams{});
  // a pure yaw error gives a yaw rate scaled by att_p.z; pure tilt, roll rate by att_p.x
  const Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  const Eigen::Quaterniond yaw(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitZ()));
  const Eigen::Vector3d w1 = fc.AttitudeRates(q, yaw, 0.0);
  EXPECT_NEAR(w1.x(), 0.0, 1e-12);
  EXPECT_NEAR(w1.y(), 0.0, 1e-12);
  const double yaw_w = P.att_p.z() / P.att_p.x();
  EXPECT_NEAR(w1.z(), std::min(2.0 * std::sin(yaw_w * 0.1) * P.att_p.x(), P.rate_max_rad_s.z()), 1e-9);
  EXPECT_NEAR(w1.z(), 0.2 * P.att_p.z(), 0.01);  // about the yaw gain for small errors
  const Eigen::Quaterniond roll(Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()));
  const Eigen::Vector3d w2 = fc.AttitudeRates(q, roll, 0.0);
  EXPECT_NEAR(w2.x(), std::min(2.0 * std::sin(0.1) * P.att_p.x(), P.rate_max_rad_s.x()), 1e-9);
  EXPECT_NEAR(w2.z(), 0.0, 1e-12);
  // the yaw-rate feed-forward appears about z_W
  const Eigen::Vector3d w3 = fc.AttitudeRates(q, q, 0.5);
  EXPECT_NEAR(w3.z(), 0.5, 1e-12);
}

}  // namespace
}  // namespace asaa::core
