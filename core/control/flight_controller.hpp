#pragma once
// PX4-style multicopter cascade (robot software): position P -> velocity PID
// -> acceleration and thrust vector (tilt and thrust limits) -> attitude
// (quaternion error, tilt first then yaw, as PX4's AttitudeControl) -> body
// rate PID -> mixer (core/control/mixer.hpp). Frames: W ENU-like (z up), B FLU.

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/control/mixer.hpp"
#include "core/serialize.hpp"
#include "core/vehicle.hpp"

namespace asaa::core {

/// What the planner wants the body to do now.
struct FlightSetpoint {
  Eigen::Vector3d p_W = Eigen::Vector3d::Zero();  // position (m)
  Eigen::Vector3d v_W = Eigen::Vector3d::Zero();  // velocity feed-forward (m/s)
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero();  // acceleration feed-forward (m/s^2)
  double yaw_rad = 0.0;                           // heading (rad)
  double yaw_rate_rad_s = 0.0;                    // yaw rate feed-forward about z_W (rad/s)
};

struct FlightControllerParams {
  Eigen::Vector3d pos_p{0.95, 0.95, 1.0};     // position gain, x y z (1/s)
  Eigen::Vector3d vel_p{1.8, 1.8, 4.0};       // velocity P (1/s)
  Eigen::Vector3d vel_i{0.2, 0.2, 2.0};       // velocity I (1/s^2)
  Eigen::Vector3d vel_d{0.2, 0.2, 0.0};       // velocity D on (a_ff - measured acceleration) (-)
  Eigen::Vector3d vel_i_limit_mps2{2.0, 2.0, 3.0};  // integrator bound (m/s^2)
  double vel_d_lpf_hz = 5.0;                  // low-pass of the measured acceleration (Hz)
  double vel_max_xy_mps = 4.0;                // horizontal velocity setpoint limit (m/s)
  double vel_max_z_mps = 2.0;                 // vertical velocity setpoint limit (m/s)
  double acc_max_xy_mps2 = 6.0;               // horizontal acceleration limit (m/s^2)
  double acc_max_up_mps2 = 4.0;               // upward acceleration limit (m/s^2)
  double acc_max_down_mps2 = 4.0;             // downward acceleration limit (m/s^2)
  double tilt_max_deg = 35.0;                 // thrust vector tilt limit (deg)
  double thrust_min_fraction = 0.1;           // collective thrust floor, of 4 f_max (-)
  double thrust_max_fraction = 0.9;           // collective thrust ceiling, of 4 f_max (-)
  Eigen::Vector3d att_p{6.5, 6.5, 2.8};       // attitude gain roll pitch yaw (1/s); yaw weight = p_z / p_x
  Eigen::Vector3d rate_max_rad_s{3.8, 3.8, 2.0};  // body rate setpoint limit; z is the yaw rate limit (rad/s)
  Eigen::Vector3d rate_p{18.0, 18.0, 8.0};    // body rate P (1/s), times the inertia
  Eigen::Vector3d rate_i{5.0, 5.0, 2.0};      // body rate I (1/s^2), times the inertia
  Eigen::Vector3d rate_d{0.15, 0.15, 0.0};    // body rate D (-), times the inertia
  Eigen::Vector3d rate_i_limit_rad_s2{8.0, 8.0, 4.0};  // integrator bound (rad/s^2)
  double rate_d_lpf_hz = 30.0;                // low-pass of the measured angular acceleration (Hz)
  bool gyroscopic_compensation = true;        // add w x (J w) to the torque (-)

  template <typename Archive>
  void Serialize(Archive* a) {
    a->Visit("pos_p", &pos_p, Check().NonNegative());
    a->Visit("vel_p", &vel_p, Check().NonNegative());
    a->Visit("vel_i", &vel_i, Check().NonNegative());
    a->Visit("vel_d", &vel_d, Check().NonNegative());
    a->Visit("vel_i_limit_mps2", &vel_i_limit_mps2, Check().NonNegative());
    a->Visit("vel_d_lpf_hz", &vel_d_lpf_hz, Check().Positive());
    a->Visit("vel_max_xy_mps", &vel_max_xy_mps, Check().Positive());
    a->Visit("vel_max_z_mps", &vel_max_z_mps, Check().Positive());
    a->Visit("acc_max_xy_mps2", &acc_max_xy_mps2, Check().Positive());
    a->Visit("acc_max_up_mps2", &acc_max_up_mps2, Check().Positive());
    a->Visit("acc_max_down_mps2", &acc_max_down_mps2, Check().Positive());
    a->Visit("tilt_max_deg", &tilt_max_deg, Check().In(1.0, 89.0));
    a->Visit("thrust_min_fraction", &thrust_min_fraction, Check().In(0.0, 1.0));
    a->Visit("thrust_max_fraction", &thrust_max_fraction, Check().In(0.0, 1.0));
    a->Order("thrust_min_fraction", thrust_min_fraction, "thrust_max_fraction", thrust_max_fraction);
    a->Visit("att_p", &att_p, Check().NonNegative());
    a->Visit("rate_max_rad_s", &rate_max_rad_s, Check().Positive());
    a->Visit("rate_p", &rate_p, Check().NonNegative());
    a->Visit("rate_i", &rate_i, Check().NonNegative());
    a->Visit("rate_d", &rate_d, Check().NonNegative());
    a->Visit("rate_i_limit_rad_s2", &rate_i_limit_rad_s2, Check().NonNegative());
    a->Visit("rate_d_lpf_hz", &rate_d_lpf_hz, Check().Positive());
    a->Visit("gyroscopic_compensation", &gyroscopic_compensation, Check());
  }
};

/// Intermediate values of the last Update, for logs and tests.
struct ControllerDebug {
  Eigen::Vector3d v_sp_W = Eigen::Vector3d::Zero();   // velocity setpoint (m/s)
  Eigen::Vector3d a_sp_W = Eigen::Vector3d::Zero();   // acceleration setpoint, limited (m/s^2)
  Eigen::Vector3d thrust_W = Eigen::Vector3d::Zero(); // desired thrust vector (N)
  Eigen::Quaterniond q_sp_WB = Eigen::Quaterniond::Identity();  // attitude setpoint
  Eigen::Vector3d w_sp_B = Eigen::Vector3d::Zero();   // body rate setpoint (rad/s)
  bool tilt_limited = false;                          // the thrust vector was tilt/magnitude limited
  MixerResult mix;                                    // demanded and achieved [T, tau]
};

class FlightController {
 public:
  /// gravity_mps2: the gravity the robot was calibrated with (m/s^2).
  FlightController(const FlightControllerParams& params, const VehicleParams& vehicle,
                   double gravity_mps2 = kGravity_mps2);
  /// Clear integrators and filters (after a reset of the vehicle).
  void Reset();
  /// One control step of dt_s (> 0) from the autopilot's state estimate;
  /// returns the rotor speed setpoints (rad/s).
  RotorCommand Update(double dt_s, const PoseStamped& state, const FlightSetpoint& sp);
  [[nodiscard]] const ControllerDebug& debug() const { return debug_; }
  [[nodiscard]] const FlightControllerParams& params() const { return params_; }

  /// PX4's attitude law: body rate setpoint (rad/s) from the attitude q_WB to
  /// q_sp_WB, tilt prioritised over yaw by att_p.z / att_p.x, plus the yaw-rate
  /// feed-forward about z_W, limited by rate_max_rad_s.
  [[nodiscard]] Eigen::Vector3d AttitudeRates(const Eigen::Quaterniond& q_WB,
                                              const Eigen::Quaterniond& q_sp_WB,
                                              double yaw_rate_ff_rad_s) const;

 private:
  FlightControllerParams params_;
  VehicleParams vehicle_;
  double gravity_mps2_;  // (m/s^2)
  // state between steps
  Eigen::Vector3d vel_int_ = Eigen::Vector3d::Zero();   // (m/s^2)
  Eigen::Vector3d rate_int_ = Eigen::Vector3d::Zero();  // (rad/s^2)
  Eigen::Vector3d v_prev_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d acc_lpf_W_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d w_prev_B_ = Eigen::Vector3d::Zero();
  Eigen::Vector3d wdot_lpf_B_ = Eigen::Vector3d::Zero();
  bool has_prev_ = false;
  bool thrust_saturated_ = false;  // previous step: tilt/thrust limit active
  bool mixer_saturated_ = false;   // previous step: mixer saturated
  ControllerDebug debug_;
};

}  // namespace asaa::core
