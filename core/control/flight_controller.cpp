#include "core/control/flight_controller.hpp"

#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace asaa::core {

namespace {


// horizontal norm limit, in place
void LimitXy(Eigen::Vector3d* v, double max_norm) {
  const double n = std::hypot(v->x(), v->y());
  if (n > max_norm && n > 0.0) {
    v->x() *= max_norm / n;
    v->y() *= max_norm / n;
  }
}

// low-pass factor of a first-order filter at cutoff f for step dt
double LpfAlpha(double f_hz, double dt) {
  const double rc = 1.0 / (2.0 * kPi * f_hz);
  return dt / (rc + dt);
}

Eigen::Quaterniond Canonical(const Eigen::Quaterniond& q) {
  return q.w() < 0.0 ? Eigen::Quaterniond(-q.w(), -q.x(), -q.y(), -q.z()) : q;
}

// The shortest rotation taking direction a to b, for a and b not opposite:
// Eigen's Quaternion::FromTwoVectors term for term (so the same bits) without
// its opposite-vector branch, whose JacobiSVD took 2/3 of this file's compile time.
Eigen::Quaterniond ShortestRotation(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d v0 = a.normalized();
  const Eigen::Vector3d v1 = b.normalized();
  const double c = v1.dot(v0);
  const double s = std::sqrt((1.0 + c) * 2.0);
  const Eigen::Vector3d v = v0.cross(v1) * (1.0 / s);
  return Eigen::Quaterniond(s * 0.5, v.x(), v.y(), v.z());
}

}  // namespace

FlightController::FlightController(const FlightControllerParams& params,
                                   const VehicleParams& vehicle, double gravity_mps2)
    : params_(params), vehicle_(vehicle), gravity_mps2_(gravity_mps2) {
  if (params_.thrust_min_fraction >= params_.thrust_max_fraction)
    throw std::invalid_argument(
        "flight controller: thrust_min_fraction must be below thrust_max_fraction");
  Reset();
}

void FlightController::Reset() {
  vel_int_.setZero();
  rate_int_.setZero();
  v_prev_W_.setZero();
  acc_lpf_W_.setZero();
  w_prev_B_.setZero();
  wdot_lpf_B_.setZero();
  has_prev_ = false;
  thrust_saturated_ = false;
  mixer_saturated_ = false;
  debug_ = ControllerDebug{};
}

Eigen::Vector3d FlightController::AttitudeRates(const Eigen::Quaterniond& q_WB,
                                                const Eigen::Quaterniond& q_sp_WB,
                                                double yaw_rate_ff_rad_s) const {
  const FlightControllerParams& P = params_;
  const Eigen::Quaterniond q = q_WB.normalized();
  Eigen::Quaterniond qd = q_sp_WB.normalized();
  // reduced setpoint: the shortest rotation of the thrust axis, ignoring yaw
  const Eigen::Vector3d e_z = q * Eigen::Vector3d::UnitZ();
  const Eigen::Vector3d e_z_d = qd * Eigen::Vector3d::UnitZ();
  Eigen::Quaterniond qd_red = qd;
  if (e_z.dot(e_z_d) > -1.0 + 1e-5) {
    qd_red = ShortestRotation(e_z, e_z_d) * q;
  }
  // mix in the yaw part with the yaw weight
  const double yaw_w = P.att_p.x() > 0.0 ? std::clamp(P.att_p.z() / P.att_p.x(), 0.0, 1.0) : 0.0;
  Eigen::Quaterniond q_mix = Canonical(qd_red.inverse() * qd);
  const double w0 = std::clamp(q_mix.w(), -1.0, 1.0);
  const double w3 = std::clamp(q_mix.z(), -1.0, 1.0);
  qd = qd_red * Eigen::Quaterniond(std::cos(yaw_w * std::acos(w0)), 0.0, 0.0,
                                   std::sin(yaw_w * std::asin(w3)));
  // error quaternion from q to qd, sin(angle/2)-scaled axis
  const Eigen::Quaterniond qe = Canonical(q.inverse() * qd);
  const Eigen::Vector3d eq = 2.0 * qe.vec();
  // as PX4: the yaw error is already weighted, so yaw uses the roll gain
  Eigen::Vector3d gain = P.att_p;
  gain.z() = P.att_p.x();
  Eigen::Vector3d w_sp = eq.cwiseProduct(gain);
  // yaw rate feed-forward about z_W, expressed in B
  w_sp += (q.inverse() * Eigen::Vector3d::UnitZ()) * yaw_rate_ff_rad_s;
  for (int i = 0; i < 3; ++i) w_sp[i] = std::clamp(w_sp[i], -P.rate_max_rad_s[i], P.rate_max_rad_s[i]);
  return w_sp;
}

RotorCommand FlightController::Update(double dt_s, const PoseStamped& state,
                                      const FlightSetpoint& sp) {
  const FlightControllerParams& P = params_;
  const double dt = std::max(dt_s, 1e-6);
  const double m = vehicle_.mass_kg;
  const double g = gravity_mps2_;
  const double f_rotor_max = vehicle_.k_thrust * vehicle_.omega_max_rad_s * vehicle_.omega_max_rad_s;
  const double T_min = P.thrust_min_fraction * 4.0 * f_rotor_max;
  const double T_max = P.thrust_max_fraction * 4.0 * f_rotor_max;
  const Eigen::Quaterniond q = state.q_WB.normalized();

  // measured derivatives, low-passed
  if (!has_prev_) {
    v_prev_W_ = state.v_WB;
    w_prev_B_ = state.w_B;
    has_prev_ = true;
  }
  const double av = LpfAlpha(P.vel_d_lpf_hz, dt);
  acc_lpf_W_ += av * ((state.v_WB - v_prev_W_) / dt - acc_lpf_W_);
  v_prev_W_ = state.v_WB;
  const double aw = LpfAlpha(P.rate_d_lpf_hz, dt);
  wdot_lpf_B_ += aw * ((state.w_B - w_prev_B_) / dt - wdot_lpf_B_);
  w_prev_B_ = state.w_B;

  // position P -> velocity setpoint
  Eigen::Vector3d v_sp = sp.v_W + P.pos_p.cwiseProduct(sp.p_W - state.p_WB);
  LimitXy(&v_sp, P.vel_max_xy_mps);
  v_sp.z() = std::clamp(v_sp.z(), -P.vel_max_z_mps, P.vel_max_z_mps);

  // velocity PID -> acceleration setpoint
  const Eigen::Vector3d e_v = v_sp - state.v_WB;
  // D on the velocity error's derivative, with the feed-forward acceleration
  // as the setpoint's derivative (so D does not fight the feed-forward)
  Eigen::Vector3d a_sp = sp.a_W + P.vel_p.cwiseProduct(e_v) + vel_int_ +
                         P.vel_d.cwiseProduct(sp.a_W - acc_lpf_W_);
  LimitXy(&a_sp, P.acc_max_xy_mps2);
  a_sp.z() = std::clamp(a_sp.z(), -P.acc_max_down_mps2, P.acc_max_up_mps2);
  // integrate unless the thrust was limited (anti-windup)
  if (!thrust_saturated_) {
    vel_int_ += P.vel_i.cwiseProduct(e_v) * dt;
    for (int i = 0; i < 3; ++i)
      vel_int_[i] = std::clamp(vel_int_[i], -P.vel_i_limit_mps2[i], P.vel_i_limit_mps2[i]);
  }

  // thrust vector: vertical first, then tilt and magnitude limits
  Eigen::Vector3d F = m * (a_sp + Eigen::Vector3d(0.0, 0.0, g));
  bool limited = false;
  if (F.z() < T_min) {
    F.z() = T_min;
    limited = true;
  }
  if (F.z() > T_max) {
    F.z() = T_max;
    limited = true;
  }
  const double tilt_max = DegToRad(P.tilt_max_deg);
  double h_max = F.z() * std::tan(tilt_max);
  h_max = std::min(h_max, std::sqrt(std::max(T_max * T_max - F.z() * F.z(), 0.0)));
  if (std::hypot(F.x(), F.y()) > h_max) {
    LimitXy(&F, h_max);
    limited = true;
  }
  thrust_saturated_ = limited;

  // attitude setpoint: body z along F, heading from the yaw setpoint
  const Eigen::Vector3d z_B = F.normalized();
  const Eigen::Vector3d y_C(-std::sin(sp.yaw_rad), std::cos(sp.yaw_rad), 0.0);
  Eigen::Vector3d x_B = y_C.cross(z_B);
  if (x_B.norm() < 1e-6) x_B = Eigen::Vector3d(std::cos(sp.yaw_rad), std::sin(sp.yaw_rad), 0.0);
  x_B.normalize();
  const Eigen::Vector3d y_B = z_B.cross(x_B);
  Eigen::Matrix3d R_sp;
  R_sp.col(0) = x_B;
  R_sp.col(1) = y_B;
  R_sp.col(2) = z_B;
  const Eigen::Quaterniond q_sp(R_sp);
  const double thrust = F.norm();

  // attitude -> body rates
  const Eigen::Vector3d w_sp = AttitudeRates(q, q_sp, sp.yaw_rate_rad_s);

  // body rate PID -> torque
  const Eigen::Vector3d e_w = w_sp - state.w_B;
  const Eigen::Vector3d ang_acc =
      P.rate_p.cwiseProduct(e_w) + rate_int_ - P.rate_d.cwiseProduct(wdot_lpf_B_);
  const Eigen::Vector3d& J = vehicle_.inertia_kgm2;
  Eigen::Vector3d tau = J.cwiseProduct(ang_acc);
  if (P.gyroscopic_compensation) tau += state.w_B.cross(J.cwiseProduct(state.w_B));
  if (!mixer_saturated_) {
    rate_int_ += P.rate_i.cwiseProduct(e_w) * dt;
    for (int i = 0; i < 3; ++i)
      rate_int_[i] = std::clamp(rate_int_[i], -P.rate_i_limit_rad_s2[i], P.rate_i_limit_rad_s2[i]);
  }

  // mixer
  const Eigen::Vector4d demand(thrust, tau.x(), tau.y(), tau.z());
  debug_.mix = Mix(demand, vehicle_);
  mixer_saturated_ = debug_.mix.saturated;

  debug_.v_sp_W = v_sp;
  debug_.a_sp_W = a_sp;
  debug_.thrust_W = F;
  debug_.q_sp_WB = q_sp;
  debug_.w_sp_B = w_sp;
  debug_.tilt_limited = limited;

  RotorCommand cmd;
  cmd.omega_rad_s = debug_.mix.omega_rad_s;
  return cmd;
}

}  // namespace asaa::core
