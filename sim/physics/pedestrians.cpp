#include "sim/physics/pedestrians.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
constexpr double kStride_m = 1.4;  // one gait cycle (two steps) per this distance

bool Inside(const RegionConfig& r, const Eigen::Vector2d& p) {
  return p.x() >= r.min.x() && p.x() <= r.max.x() && p.y() >= r.min.y() && p.y() <= r.max.y();
}

}  // namespace

Pedestrians::Pedestrians(const WorldConfig& world, const PhysicsParams& physics, std::uint64_t seed)
    : world_(world), physics_(physics), rng_(seed * 0x9E3779B97F4A7C15ULL ^ 0x70656465737472ULL) {
  for (const ObjectConfig& o : world_.objects) {
    Footprint f;
    f.c = o.position.head<2>();
    if (o.type == ObjectType::kBox) {
      f.box = true;
      f.half = 0.5 * o.size.head<2>();
      const double yaw = core::DegToRad(o.yaw_deg);
      f.cos_yaw = std::cos(yaw);
      f.sin_yaw = std::sin(yaw);
      f.bound = f.half.norm();
    } else {
      f.box = false;
      f.radius = o.radius;
      f.bound = o.radius;
    }
    // objects entirely above head height do not block walking
    const double z_min = o.position.z() - 0.5 * (o.type == ObjectType::kBox ? o.size.z() : o.height);
    if (z_min < 1.8) footprints_.push_back(f);
  }
  for (size_t g = 0; g < world_.pedestrian_groups.size(); ++g) {
    const PedestrianGroupConfig& gc = world_.pedestrian_groups[g];
    const int n = static_cast<int>(std::lround(gc.count * world_.density_scale));
    for (int k = 0; k < n; ++k) {
      Agent a;
      a.group = static_cast<int>(g);
      agents_.push_back(a);
      PedestrianState s;
      s.radius_m = gc.radius_m;
      s.height_m = gc.height_m;
      states_.push_back(s);
    }
  }
  pending_respawn_.assign(agents_.size(), false);
  for (size_t i = 0; i < agents_.size(); ++i) {
    // a slot that finds no free place waits at an unreachable spot until it does
    states_[i].p_W = Eigen::Vector2d(1e6 + 10.0 * static_cast<double>(i), 1e6);
  }
  for (size_t i = 0; i < agents_.size(); ++i) {
    if (!Spawn(i, true)) pending_respawn_[i] = true;
  }
}

Eigen::Vector2d Pedestrians::RandomIn(const RegionConfig& r) {
  std::uniform_real_distribution<double> ux(r.min.x(), r.max.x());
  std::uniform_real_distribution<double> uy(r.min.y(), r.max.y());
  const double x = ux(rng_);
  const double y = uy(rng_);
  return {x, y};
}

void Pedestrians::MakeRoute(size_t i) {
  Agent& a = agents_[i];
  const PedestrianGroupConfig& gc = world_.pedestrian_groups[static_cast<size_t>(a.group)];
  std::uniform_real_distribution<double> uj(-gc.waypoint_jitter_m, gc.waypoint_jitter_m);
  a.route.clear();
  for (const Eigen::Vector2d& w : gc.waypoints) {
    const double jx = uj(rng_);
    const double jy = uj(rng_);
    a.route.emplace_back(w.x() + jx, w.y() + jy);
  }
  a.route.push_back(RandomIn(gc.goal));
  std::uniform_real_distribution<double> us(gc.speed_min_mps, std::max(gc.speed_min_mps, gc.speed_max_mps));
  a.v0 = us(rng_);
  a.next = 0;
}

bool Pedestrians::Free(size_t i, const Eigen::Vector2d& p) const {
  const double ri = states_[i].radius_m;
  for (size_t j = 0; j < states_.size(); ++j) {
    if (j == i || pending_respawn_[j]) continue;
    const double need = 1.2 * (ri + states_[j].radius_m);
    if ((states_[j].p_W - p).squaredNorm() < need * need) return false;
  }
  for (const Footprint& f : footprints_) {
    if ((p - Nearest(f, p)).norm() < ri + 0.1) return false;
  }
  return true;
}

bool Pedestrians::Spawn(size_t i, bool along_route) {
  Agent& a = agents_[i];
  const PedestrianGroupConfig& gc = world_.pedestrian_groups[static_cast<size_t>(a.group)];
  for (int attempt = 0; attempt < 30; ++attempt) {
    MakeRoute(i);
    Eigen::Vector2d p = RandomIn(gc.spawn);
    size_t next = 0;
    if (along_route) {
      // a point at a uniform arc length along spawn -> waypoints -> goal
      std::vector<Eigen::Vector2d> poly{p};
      poly.insert(poly.end(), a.route.begin(), a.route.end());
      double total = 0.0;
      for (size_t k = 1; k < poly.size(); ++k) total += (poly[k] - poly[k - 1]).norm();
      std::uniform_real_distribution<double> us(0.0, 0.9 * total);
      double s = us(rng_);
      for (size_t k = 1; k < poly.size(); ++k) {
        const double len = (poly[k] - poly[k - 1]).norm();
        if (s <= len || k + 1 == poly.size()) {
          p = poly[k - 1] + (len > 0 ? s / len : 0.0) * (poly[k] - poly[k - 1]);
          next = k - 1;
          break;
        }
        s -= len;
      }
    }
    if (!Free(i, p)) continue;
    PedestrianState& st = states_[i];
    st.id = next_id_++;
    st.p_W = p;
    a.next = next;
    const Eigen::Vector2d d = a.route[a.next] - p;
    st.v_W = d.norm() > 1e-9 ? Eigen::Vector2d(a.v0 * d.normalized()) : Eigen::Vector2d::Zero();
    std::uniform_real_distribution<double> uphase(0.0, 2.0 * kPi);
    st.gait_phase = uphase(rng_);
    pending_respawn_[i] = false;
    return true;
  }
  return false;
}

Eigen::Vector2d Pedestrians::Nearest(const Footprint& f, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - f.c;
  if (!f.box) {
    const double n = d.norm();
    if (n <= f.radius) return p;
    return f.c + d * (f.radius / n);
  }
  // into the box frame, clamp, back
  const double lx = f.cos_yaw * d.x() + f.sin_yaw * d.y();
  const double ly = -f.sin_yaw * d.x() + f.cos_yaw * d.y();
  const double cx = std::clamp(lx, -f.half.x(), f.half.x());
  const double cy = std::clamp(ly, -f.half.y(), f.half.y());
  return f.c + Eigen::Vector2d(f.cos_yaw * cx - f.sin_yaw * cy, f.sin_yaw * cx + f.cos_yaw * cy);
}

void Pedestrians::Step(double dt) {
  const size_t n = states_.size();
  const double range = physics_.ped_interaction_range_m;
  const double lambda = physics_.ped_anisotropy;
  std::vector<Eigen::Vector2d> accel(n, Eigen::Vector2d::Zero());
  for (size_t i = 0; i < n; ++i) {
    if (pending_respawn_[i]) continue;
    const PedestrianState& si = states_[i];
    const Agent& a = agents_[i];
    Eigen::Vector2d e = a.route[a.next] - si.p_W;
    e = e.norm() > 1e-9 ? Eigen::Vector2d(e.normalized()) : Eigen::Vector2d::Zero();
    // driving term
    Eigen::Vector2d f = (a.v0 * e - si.v_W) / physics_.ped_relaxation_s;
    // other pedestrians: exponential repulsion, anisotropic, plus body force on overlap
    for (size_t j = 0; j < n; ++j) {
      if (j == i || pending_respawn_[j]) continue;
      const Eigen::Vector2d d_ij = si.p_W - states_[j].p_W;
      const double d = d_ij.norm();
      if (d > range || d < 1e-9) continue;
      const Eigen::Vector2d n_ij = d_ij / d;
      const double r_ij = si.radius_m + states_[j].radius_m;
      const double cos_phi = -n_ij.dot(e);
      const double w = lambda + (1.0 - lambda) * 0.5 * (1.0 + cos_phi);
      double mag = w * physics_.ped_repulsion_A_N * std::exp((r_ij - d) / physics_.ped_repulsion_B_m);
      if (d < r_ij) mag += physics_.ped_body_k * (r_ij - d);
      f += mag * n_ij;
    }
    // walls and obstacles: from the nearest point of each footprint
    for (const Footprint& fp : footprints_) {
      if ((si.p_W - fp.c).norm() - fp.bound > range) continue;
      const Eigen::Vector2d q = Nearest(fp, si.p_W);
      Eigen::Vector2d d_iw = si.p_W - q;
      double d = d_iw.norm();
      if (d < 1e-9) {  // inside: push away from the centre
        d_iw = si.p_W - fp.c;
        d = 0.0;
        if (d_iw.norm() < 1e-9) d_iw = Eigen::Vector2d::UnitX();
      }
      const Eigen::Vector2d n_iw = d_iw.normalized();
      double mag = physics_.ped_wall_A_N * std::exp((si.radius_m - d) / physics_.ped_wall_B_m);
      if (d < si.radius_m) mag += physics_.ped_body_k * (si.radius_m - d);
      f += mag * n_iw;
    }
    accel[i] = f;
  }
  for (size_t i = 0; i < n; ++i) {
    if (pending_respawn_[i]) {
      Spawn(i, false);
      continue;
    }
    PedestrianState& s = states_[i];
    Agent& a = agents_[i];
    s.v_W += dt * accel[i];
    const double cap = physics_.ped_speed_cap * a.v0;
    const double speed = s.v_W.norm();
    if (speed > cap) s.v_W *= cap / speed;
    s.p_W += dt * s.v_W;
    s.gait_phase = std::fmod(s.gait_phase + 2.0 * kPi * s.v_W.norm() * dt / kStride_m, 2.0 * kPi);
    // route progress
    const PedestrianGroupConfig& gc = world_.pedestrian_groups[static_cast<size_t>(a.group)];
    const bool last = a.next + 1 == a.route.size();
    if (!last && (a.route[a.next] - s.p_W).norm() < physics_.ped_waypoint_radius_m) ++a.next;
    const RegionConfig& b = world_.bounds;
    const bool out = s.p_W.x() < b.min.x() - 1.0 || s.p_W.x() > b.max.x() + 1.0 ||
                     s.p_W.y() < b.min.y() - 1.0 || s.p_W.y() > b.max.y() + 1.0;
    if ((last && Inside(gc.goal, s.p_W)) || out) {
      if (out) ++left_bounds_; else ++goals_reached_;
      pending_respawn_[i] = true;
      if (!Spawn(i, false)) {
        // no free place at the spawn now: wait out of the way and retry next step
        s.p_W = Eigen::Vector2d(1e6 + 10.0 * static_cast<double>(i), 1e6);
        s.v_W.setZero();
      }
    }
  }
}

}  // namespace asaa::sim
