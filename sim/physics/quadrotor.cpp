#include "sim/physics/quadrotor.hpp"

#include <cmath>
#include <cstdlib>
#include <mutex>
#include <type_traits>

#include <ode/ode.h>

namespace asaa::sim {
namespace {

static_assert(std::is_same<dReal, double>::value, "ODE must be double precision");

std::once_flag g_ode_init;

void EnsureOdeThread() {
  std::call_once(g_ode_init, [] { dInitODE2(0); });
  // every thread that steps a world needs its own ODE data; cheap after the first call
  thread_local bool allocated = false;
  if (!allocated) {
    if (dAllocateODEDataForThread(dAllocateMaskAll) == 0) std::abort();
    allocated = true;
  }
}

Eigen::Vector3d ToEigen(const dReal* v) { return {v[0], v[1], v[2]}; }

// fraction of the gap a first-order lag of time constant tau closes in dt
double LagGain(double dt, double tau) { return 1.0 - std::exp(-dt / tau); }

Eigen::Quaterniond ToEigenQ(const dReal* q) { return Eigen::Quaterniond(q[0], q[1], q[2], q[3]); }

void SetQuaternion(dBodyID b, const Eigen::Quaterniond& q) {
  dQuaternion dq = {q.w(), q.x(), q.y(), q.z()};
  dBodySetQuaternion(b, dq);
}

}  // namespace

Quadrotor::Quadrotor(const core::VehicleParams& vehicle, const PhysicsParams& physics, double dt_s)
    : vehicle_(vehicle),
      physics_(physics),
      dt_s_(dt_s),
      lag_gain_up_(LagGain(dt_s, vehicle.tau_up_s)),
      lag_gain_down_(LagGain(dt_s, vehicle.tau_down_s)) {
  EnsureOdeThread();
  world_ = dWorldCreate();
  threading_ = dThreadingAllocateSelfThreadedImplementation();
  dWorldSetStepThreadingImplementation(world_, dThreadingImplementationGetFunctions(threading_),
                                       threading_);
  dWorldSetGravity(world_, 0.0, 0.0, -physics_.gravity_mps2);
  dWorldSetAutoDisableFlag(world_, 0);

  body_ = dBodyCreate(world_);
  dMass m;
  const Eigen::Vector3d& I = vehicle_.inertia_kgm2;
  dMassSetParameters(&m, vehicle_.BodyMass(), 0, 0, 0, I.x(), I.y(), I.z(), 0, 0, 0);
  dBodySetMass(body_, &m);

  head_ = dBodyCreate(world_);
  // the head is small: a light cube-like inertia with the given I_zz
  const double izz_h = vehicle_.HeadIzz();
  dMass mh;
  dMassSetParameters(&mh, vehicle_.HeadMass(), 0, 0, 0, izz_h, izz_h, izz_h, 0, 0, 0);
  dBodySetMass(head_, &mh);
  dBodySetGyroscopicMode(body_, 1);
  dBodySetGyroscopicMode(head_, 1);

  hinge_ = dJointCreateHinge(world_, nullptr);
  auto* fb = new dJointFeedback();
  feedback_ = fb;
  Reset(Eigen::Vector3d(0, 0, 1), 0.0);
}

Quadrotor::~Quadrotor() {
  EnsureOdeThread();
  dJointDestroy(hinge_);
  dBodyDestroy(head_);
  dBodyDestroy(body_);
  dWorldDestroy(world_);
  dThreadingFreeImplementation(threading_);
  delete static_cast<dJointFeedback*>(feedback_);
}

void Quadrotor::Reset(const Eigen::Vector3d& p_WB, double yaw_rad, const Eigen::Vector3d& v_WB) {
  const Eigen::Quaterniond q(Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()));
  // detach the hinge before moving the bodies, then re-attach at the new pose
  dJointAttach(hinge_, nullptr, nullptr);
  dBodySetPosition(body_, p_WB.x(), p_WB.y(), p_WB.z());
  SetQuaternion(body_, q);
  const Eigen::Vector3d p_WH = p_WB + q * vehicle_.p_BH;
  dBodySetPosition(head_, p_WH.x(), p_WH.y(), p_WH.z());
  SetQuaternion(head_, q);
  for (dBodyID b : {body_, head_}) {
    dBodySetLinearVel(b, 0, 0, 0);
    dBodySetAngularVel(b, 0, 0, 0);
    dBodySetForce(b, 0, 0, 0);
    dBodySetTorque(b, 0, 0, 0);
  }
  // body1 = head, body2 = body: the hinge angle is the head's rotation relative to the body
  dJointAttach(hinge_, head_, body_);
  dBodySetLinearVel(body_, v_WB.x(), v_WB.y(), v_WB.z());
  dBodySetLinearVel(head_, v_WB.x(), v_WB.y(), v_WB.z());
  dJointSetHingeAnchor(hinge_, p_WH.x(), p_WH.y(), p_WH.z());
  const Eigen::Vector3d z = q * Eigen::Vector3d::UnitZ();
  dJointSetHingeAxis(hinge_, z.x(), z.y(), z.z());
  dJointSetFeedback(hinge_, static_cast<dJointFeedback*>(feedback_));
  SetHeadLocked(head_locked_);
  const double w_hover = vehicle_.HoverOmega(physics_.gravity_mps2);
  omega_.fill(std::min(w_hover, vehicle_.omega_max_rad_s));
  RefreshState();
}

void Quadrotor::SetHeadLocked(bool locked) {
  head_locked_ = locked;
  if (locked) {
    dJointSetHingeParam(hinge_, dParamLoStop, 0.0);
    dJointSetHingeParam(hinge_, dParamHiStop, 0.0);
    dJointSetHingeParam(hinge_, dParamVel, 0.0);
    dJointSetHingeParam(hinge_, dParamFMax, 0.0);
  } else {
    dJointSetHingeParam(hinge_, dParamLoStop, -dInfinity);
    dJointSetHingeParam(hinge_, dParamHiStop, dInfinity);
    dJointSetHingeParam(hinge_, dParamFMax, vehicle_.head_torque_max_Nm);
  }
}

void Quadrotor::ApplyCommands(const core::RotorCommand& rotors, const core::HeadCommand& head,
                              double dt) {
  EnsureOdeThread();
  const dReal* R = dBodyGetRotation(body_);  // row-major 3x4
  Eigen::Matrix3d R_WB;
  R_WB << R[0], R[1], R[2], R[4], R[5], R[6], R[8], R[9], R[10];
  const Eigen::Vector3d z_W = R_WB.col(2);
  const Eigen::Vector3d p_WB = ToEigen(dBodyGetPosition(body_));
  double yaw_torque = 0.0;
  for (int i = 0; i < 4; ++i) {
    // first-order motor lag, exact discretisation, separate up/down constants
    const double cmd = std::clamp(rotors.omega_rad_s[i], 0.0, vehicle_.omega_max_rad_s);
    const bool up = cmd > omega_[i];
    const double gain = dt == dt_s_ ? (up ? lag_gain_up_ : lag_gain_down_)
                                            : LagGain(dt, up ? vehicle_.tau_up_s : vehicle_.tau_down_s);
    omega_[i] += (cmd - omega_[i]) * gain;
    omega_[i] = std::clamp(omega_[i], 0.0, vehicle_.omega_max_rad_s);
    const double thrust = vehicle_.k_thrust * omega_[i] * omega_[i];
    const Eigen::Vector3d r_B(vehicle_.rotor_x_m[i], vehicle_.rotor_y_m[i], vehicle_.rotor_height_m);
    const Eigen::Vector3d p_W = p_WB + R_WB * r_B;
    const Eigen::Vector3d F_W = thrust * z_W;
    dBodyAddForceAtPos(body_, F_W.x(), F_W.y(), F_W.z(), p_W.x(), p_W.y(), p_W.z());
    // a CCW rotor (+1) drags the body clockwise (-z_B)
    yaw_torque += -vehicle_.rotor_dir[i] * vehicle_.k_moment * thrust;
  }
  dBodyAddRelTorque(body_, 0.0, 0.0, yaw_torque);
  // linear drag in the body frame
  const Eigen::Vector3d v_B = R_WB.transpose() * ToEigen(dBodyGetLinearVel(body_));
  const Eigen::Vector3d F_drag_B = -vehicle_.linear_drag.cwiseProduct(v_B);
  dBodyAddRelForce(body_, F_drag_B.x(), F_drag_B.y(), F_drag_B.z());
  // servo: velocity setpoint under the torque limit
  if (!head_locked_) dJointSetHingeParam(hinge_, dParamVel, head.rate_rad_s);
  state_.rotor_omega_rad_s = omega_;
}

void Quadrotor::AddForceAtPoint(const Eigen::Vector3d& F_W, const Eigen::Vector3d& p_W) {
  dBodyAddForceAtPos(body_, F_W.x(), F_W.y(), F_W.z(), p_W.x(), p_W.y(), p_W.z());
}

void Quadrotor::Integrate(double dt) {
  EnsureOdeThread();
  dWorldStep(world_, dt);
  RefreshState();
}

Eigen::Vector3d Quadrotor::PointVelocity(const Eigen::Vector3d& p_W) const {
  dVector3 v;
  dBodyGetPointVel(body_, p_W.x(), p_W.y(), p_W.z(), v);
  return ToEigen(v);
}

Eigen::Vector3d Quadrotor::HingeTorqueOnBody() const {
  return ToEigen(static_cast<const dJointFeedback*>(feedback_)->t2);
}

void Quadrotor::RefreshState() {
  state_.p_WB = ToEigen(dBodyGetPosition(body_));
  state_.q_WB = ToEigenQ(dBodyGetQuaternion(body_)).normalized();
  state_.v_WB = ToEigen(dBodyGetLinearVel(body_));
  state_.w_B = state_.q_WB.conjugate() * ToEigen(dBodyGetAngularVel(body_));
  state_.head_angle_rad = dJointGetHingeAngle(hinge_);
  state_.head_rate_rad_s = dJointGetHingeAngleRate(hinge_);
  state_.q_WH = ToEigenQ(dBodyGetQuaternion(head_)).normalized();
  state_.p_WH = ToEigen(dBodyGetPosition(head_));
  state_.w_WH = ToEigen(dBodyGetAngularVel(head_));
  state_.rotor_omega_rad_s = omega_;
}

}  // namespace asaa::sim
