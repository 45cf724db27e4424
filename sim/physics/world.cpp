#include "sim/physics/world.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;

const char* KindName(ContactKind k) {
  switch (k) {
    case ContactKind::kStatic: return "static";
    case ContactKind::kPedestrian: return "pedestrian";
    case ContactKind::kGround: return "ground";
  }
  return "static";
}

}  // namespace

World::World(const WorldConfig& world, const PhysicsParams& physics, double dt_s,
             const core::VehicleParams& vehicle, std::uint64_t seed)
    : config_(world),
      physics_(physics),
      dt_s_(dt_s),
      push_by_pedestrians_(physics.pedestrian_contact == PedestrianContact::kPush),
      vehicle_(vehicle),
      quad_(vehicle, physics, dt_s),
      collision_(world, vehicle, physics),
      peds_(world, physics, seed) {
  collision_.SetPedestrians(peds_.States());
  collision_.SetRobotPose(quad_.State().p_WB, quad_.State().q_WB);
}

World::~World() = default;

void World::StepPedestrians(double dt_s) {
  if (timer_ != nullptr) timer_->Mark(core::Module::kOther);  // the caller's work before
  peds_.Step(dt_s);
  if (timer_ != nullptr) timer_->Mark(core::Module::kPedestrians);
  collision_.SetPedestrians(peds_.States());
  if (timer_ != nullptr) timer_->Mark(core::Module::kCollisions);
}

void World::Step(const core::RotorCommand& rotors, const core::HeadCommand& head) {
  const double dt = dt_s_;
  if (timer_ != nullptr) timer_->Mark(core::Module::kOther);  // the caller's work before
  collision_.SetRobotPose(quad_.State().p_WB, quad_.State().q_WB);
  ProcessContacts();
  if (timer_ != nullptr) timer_->Mark(core::Module::kCollisions);
  quad_.ApplyCommands(rotors, head, dt);
  quad_.Integrate(dt);
  if (timer_ != nullptr) timer_->Mark(core::Module::kPhysics);
  t_s_ += dt;
  ++steps_;
}

void World::ProcessContacts() {
  collision_.RobotContacts(&contacts_);
  const QuadState& q = quad_.State();
  const Eigen::Vector3d z_B = q.q_WB * Eigen::Vector3d::UnitZ();
  const double tilt_deg = core::RadToDeg(std::acos(std::clamp(z_B.z(), -1.0, 1.0)));
  const auto& peds = peds_.States();
  // per other thing: the deepest point of this step
  std::map<std::pair<int, int>, const ContactPoint*> deepest;
  std::map<std::pair<int, int>, double> approach;
  for (const ContactPoint& c : contacts_) {
    Eigen::Vector3d v_other = Eigen::Vector3d::Zero();
    if (c.kind == ContactKind::kPedestrian && c.other_index >= 0 &&
        static_cast<size_t>(c.other_index) < peds.size()) {
      v_other.head<2>() = peds[static_cast<size_t>(c.other_index)].v_W;
    }
    const Eigen::Vector3d v_rel = quad_.PointVelocity(c.p_W) - v_other;
    const double vn = v_rel.dot(c.n_W);  // < 0: approaching
    // penalty response: spring-damper along the normal (never pulling), Coulomb friction
    const double fn = std::max(0.0, physics_.contact_stiffness_Npm * c.penetration_m -
                                        physics_.contact_damping_Nspm * vn);
    Eigen::Vector3d F = fn * c.n_W;
    const Eigen::Vector3d v_t = v_rel - vn * c.n_W;
    const double vt = v_t.norm();
    if (vt > 1e-9) F -= physics_.contact_friction * fn * v_t / std::max(vt, 0.05);
    if (c.kind != ContactKind::kPedestrian || push_by_pedestrians_) quad_.AddForceAtPoint(F, c.p_W);
    const std::pair<int, int> key{static_cast<int>(c.kind), c.other_id};
    auto it = deepest.find(key);
    if (it == deepest.end() || it->second->penetration_m < c.penetration_m) deepest[key] = &c;
    approach[key] = std::max(approach[key], -vn);
  }
  // episodes: begin on contact, end after contact_hysteresis_s without it
  for (const auto& [key, c] : deepest) {
    auto it = episodes_.find(key);
    if (it == episodes_.end()) {
      Episode e;
      e.event.t_s = t_s_;
      e.event.kind = KindName(c->kind);
      e.event.other_id = c->other_id;
      e.event.p_W = c->p_W;
      // the same encounter while the gap since the last contact with this thing is short
      auto enc = encounters_.find(key);
      e.event.new_encounter =
          enc == encounters_.end() || t_s_ - enc->second.last_contact_s > physics_.encounter_gap_s + 1e-12;
      if (e.event.new_encounter) enc = encounters_.insert_or_assign(key, Encounter{encounters_begun_++, t_s_}).first;
      e.event.encounter_id = enc->second.id;
      it = episodes_.emplace(key, e).first;
    }
    encounters_[key].last_contact_s = t_s_;
    Episode& e = it->second;
    e.last_contact_s = t_s_;
    const double speed_limit = c->kind == ContactKind::kGround ? physics_.crash.ground_speed_mps
                                                                : physics_.crash.speed_mps;
    const bool severe_now = approach[key] > speed_limit || tilt_deg > physics_.crash.tilt_deg;
    CollisionEvent& ev = e.event;
    if (!e.released) {
      ev.normal_speed_mps = std::max(ev.normal_speed_mps, approach[key]);
      ev.penetration_m = std::max(ev.penetration_m, c->penetration_m);
      if (severe_now) ev.severe = true;
    } else if (severe_now && !ev.severe && !e.escalated) {
      CollisionEvent up = ev;
      up.normal_speed_mps = std::max(ev.normal_speed_mps, approach[key]);
      up.penetration_m = std::max(ev.penetration_m, c->penetration_m);
      up.severe = true;
      up.escalation = true;
      released_.push_back(up);
      e.escalated = true;
    }
  }
  for (auto it = episodes_.begin(); it != episodes_.end();) {
    Episode& e = it->second;
    const bool ended = t_s_ - e.last_contact_s > physics_.contact_hysteresis_s - 1e-12;
    if (!e.released && (ended || t_s_ - e.event.t_s >= physics_.event_window_s - 1e-12)) {
      released_.push_back(e.event);
      e.released = true;
    }
    if (ended) {
      it = episodes_.erase(it);
    } else {
      ++it;
    }
  }
}

std::vector<CollisionEvent> World::TakeNewEvents() {
  std::vector<CollisionEvent> out;
  out.swap(released_);
  return out;
}

double World::ClearanceStatic() const {
  if (clearance_step_static_ != steps_) {
    clearance_static_ = collision_.StaticClearance();
    clearance_step_static_ = steps_;
  }
  return clearance_static_;
}

double World::ClearancePedestrian() const {
  if (clearance_step_ped_ != steps_) {
    clearance_ped_ = collision_.PedestrianClearance();
    clearance_step_ped_ = steps_;
  }
  return clearance_ped_;
}

void World::ResetQuad(const Eigen::Vector3d& p_WB, double yaw_rad) {
  ResetQuad(p_WB, yaw_rad, Eigen::Vector3d::Zero());
}

void World::ResetQuad(const Eigen::Vector3d& p_WB, double yaw_rad, const Eigen::Vector3d& v_WB) {
  quad_.Reset(p_WB, yaw_rad, v_WB);
  collision_.SetRobotPose(quad_.State().p_WB, quad_.State().q_WB);
  clearance_step_static_ = clearance_step_ped_ = -1;
}

void World::SetHeadLocked(bool locked) { quad_.SetHeadLocked(locked); }

}  // namespace asaa::sim
