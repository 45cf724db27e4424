#pragma once
// Analytic ray casting against the renderer's primitives, for the sensor tests.

#include <cmath>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "core/messages.hpp"
#include "core/vehicle.hpp"
#include "sim/render/renderer.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"
#include "core/units.hpp"

namespace asaa::sim::testing {

constexpr double kInf = std::numeric_limits<double>::infinity();
using ::asaa::core::kPi;

struct Hit {
  double t = kInf;  // ray parameter; with r_C.x = 1 it is the depth along x
  int instance = kInstanceNone;
};

// ray o + t d against the unit cylinder (radius 1, z in [0, 1]) in unit space
inline double UnitCylinder(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double best = kInf;
  const double a = d.x() * d.x() + d.y() * d.y();
  const double b = 2.0 * (o.x() * d.x() + o.y() * d.y());
  const double c = o.x() * o.x() + o.y() * o.y() - 1.0;
  if (a > 1e-15) {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      for (double s : {-1.0, 1.0}) {
        const double t = (-b + s * std::sqrt(disc)) / (2 * a);
        const double z = o.z() + t * d.z();
        if (t > 1e-9 && z >= 0.0 && z <= 1.0) best = std::min(best, t);
      }
    }
  }
  if (std::abs(d.z()) > 1e-15) {
    for (double zc : {0.0, 1.0}) {
      const double t = (zc - o.z()) / d.z();
      const Eigen::Vector3d p = o + t * d;
      if (t > 1e-9 && p.x() * p.x() + p.y() * p.y() <= 1.0) best = std::min(best, t);
    }
  }
  return best;
}

inline double UnitSphere(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  const double a = d.squaredNorm(), b = 2 * o.dot(d), c = o.squaredNorm() - 1.0;
  const double disc = b * b - 4 * a * c;
  if (disc < 0) return kInf;
  const double t0 = (-b - std::sqrt(disc)) / (2 * a), t1 = (-b + std::sqrt(disc)) / (2 * a);
  if (t0 > 1e-9) return t0;
  if (t1 > 1e-9) return t1;
  return kInf;
}

// axis-aligned unit box [-1, 1]^3 (slabs)
inline double UnitBox(const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  double t0 = -kInf, t1 = kInf;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) < 1e-15) {
      if (o[i] < -1 || o[i] > 1) return kInf;
      continue;
    }
    double a = (-1 - o[i]) / d[i], b = (1 - o[i]) / d[i];
    if (a > b) std::swap(a, b);
    t0 = std::max(t0, a);
    t1 = std::min(t1, b);
  }
  if (t0 > t1 || t1 < 1e-9) return kInf;
  return t0 > 1e-9 ? t0 : t1;
}

inline void Consider(double t, int inst, Hit* h) {
  if (t < h->t) {
    h->t = t;
    h->instance = inst;
  }
}

inline Hit CastWorld(const WorldConfig& w, const std::vector<PedestrianState>& peds,
                     const Eigen::Vector3d& o, const Eigen::Vector3d& d) {
  Hit h;
  if (d.z() < 0) {
    const double t = -o.z() / d.z();
    const Eigen::Vector3d p = o + t * d;
    if (p.x() >= w.bounds.min.x() && p.x() <= w.bounds.max.x() && p.y() >= w.bounds.min.y() &&
        p.y() <= w.bounds.max.y())
      Consider(t, kInstanceGround, &h);
  }
  for (size_t k = 0; k < w.objects.size(); ++k) {
    const ObjectConfig& ob = w.objects[k];
    Eigen::Affine3d M = Eigen::Affine3d::Identity();
    M.translation() = ob.position;
    M.linear() = Eigen::AngleAxisd(core::DegToRad(ob.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    double t = kInf;
    if (ob.type == ObjectType::kBox) {
      M.linear() = M.linear() * (0.5 * ob.size).asDiagonal();
      const Eigen::Affine3d Mi = M.inverse();
      t = UnitBox(Mi * o, Mi.linear() * d);
    } else {
      M.translation().z() -= 0.5 * ob.height;
      M.linear() = M.linear() * Eigen::Vector3d(ob.radius, ob.radius, ob.height).asDiagonal();
      const Eigen::Affine3d Mi = M.inverse();
      t = UnitCylinder(Mi * o, Mi.linear() * d);
    }
    Consider(t, StaticInstance(static_cast<int>(k)), &h);
  }
  for (const auto& ped : peds) {
    for (const auto& part : PedestrianParts(ped)) {
      const Eigen::Affine3d Mi = part.M_WU.inverse();
      const Eigen::Vector3d ou = Mi * o, du = Mi.linear() * d;
      const double t = part.shape == BodyPart::Shape::kCylinder ? UnitCylinder(ou, du) : UnitSphere(ou, du);
      Consider(t, PedestrianInstance(ped.id), &h);
    }
  }
  return h;
}

// analytic frame: per pixel centre, the ray of x-length 1 in C
inline void CastFrame(const WorldConfig& w, const std::vector<PedestrianState>& peds,
                      const Eigen::Isometry3d& T_WC, const core::CameraIntrinsics& K,
                      std::vector<Hit>* hits, double near_m = 0.05, double far_m = 30.0) {
  hits->assign(static_cast<size_t>(K.width) * K.height, Hit{});
  for (int v = 0; v < K.height; ++v) {
    for (int u = 0; u < K.width; ++u) {
      const Eigen::Vector3d r_C = K.BackProject(u + 0.5, v + 0.5, 1.0);
      Hit h = CastWorld(w, peds, T_WC.translation(), T_WC.linear() * r_C);
      if (h.t > far_m || h.t < near_m) h = Hit{};  // clipped by the renderer
      (*hits)[static_cast<size_t>(v) * K.width + u] = h;
    }
  }
}

// true when all 8 neighbours (inside the image) have the same analytic instance
inline bool Interior(const std::vector<Hit>& hits, int w, int h, int u, int v) {
  const int id = hits[static_cast<size_t>(v) * w + u].instance;
  for (int dv = -1; dv <= 1; ++dv) {
    for (int du = -1; du <= 1; ++du) {
      const int uu = u + du, vv = v + dv;
      if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
      if (hits[static_cast<size_t>(vv) * w + uu].instance != id) return false;
    }
  }
  return true;
}

inline WorldConfig TestWorld() {
  WorldConfig w;
  w.name = "test";
  w.bounds.min = {-40, -40};
  w.bounds.max = {40, 40};
  ObjectConfig box;
  box.type = ObjectType::kBox;
  box.position = {6.0, 2.0, 1.0};
  box.size = {1.0, 2.0, 2.0};
  box.yaw_deg = 30.0;
  w.objects.push_back(box);
  ObjectConfig cyl;
  cyl.type = ObjectType::kCylinder;
  cyl.position = {-3.0, 7.0, 1.5};
  cyl.radius = 0.6;
  cyl.height = 3.0;
  w.objects.push_back(cyl);
  ObjectConfig box2 = box;
  box2.position = {-7.0, -4.0, 0.75};
  box2.size = {3.0, 0.5, 1.5};
  box2.yaw_deg = -50.0;
  w.objects.push_back(box2);
  ObjectConfig cyl2 = cyl;
  cyl2.position = {2.0, -8.0, 1.0};
  cyl2.radius = 0.25;
  cyl2.height = 2.0;
  w.objects.push_back(cyl2);
  return w;
}

// TestWorld plus a row of boxes 12-30 m out and a crowd walking 3-28 m out
// along x: geometry on both sides of the sensors' cull depth
inline WorldConfig DeepWorld() {
  WorldConfig w = TestWorld();
  for (int i = 0; i < 7; ++i) {
    ObjectConfig b;
    b.type = ObjectType::kBox;
    b.position = {12.0 + 3.0 * i, (i % 2 ? 1.0 : -1.0) * (1.0 + 0.3 * i), 1.0};
    b.size = {0.8, 1.5, 2.0};
    w.objects.push_back(b);
  }
  return w;
}
inline std::vector<PedestrianState> DeepCrowd(double t) {
  std::vector<PedestrianState> peds(12);
  for (size_t j = 0; j < peds.size(); ++j) {
    peds[j].id = static_cast<int>(j);
    peds[j].v_W = {0.0, j % 2 ? 0.8 : -0.8};
    peds[j].p_W = {3.0 + 2.1 * static_cast<double>(j), std::sin(0.7 * static_cast<double>(j)) + t * peds[j].v_W.y()};
    peds[j].gait_phase = 5.0 * t + static_cast<double>(j);
  }
  return peds;
}

// the same boxes in the same order, every field bit for bit
inline bool SameBoxes(const std::vector<core::BoundingBox>& a, const std::vector<core::BoundingBox>& b) {
  if (a.size() != b.size()) return false;
  for (size_t j = 0; j < a.size(); ++j)
    if (!(a[j].u_min == b[j].u_min && a[j].v_min == b[j].v_min && a[j].u_max == b[j].u_max &&
          a[j].v_max == b[j].v_max && a[j].label == b[j].label && a[j].score == b[j].score))
      return false;
  return true;
}

// a quad at p_WB with body yaw and head angle; q_WH = q_WB * Rz(head)
inline QuadState QuadAt(const Eigen::Vector3d& p_WB, double yaw, double head,
                        const core::VehicleParams& vp) {
  QuadState q;
  q.p_WB = p_WB;
  q.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()));
  q.head_angle_rad = head;
  q.q_WH = q.q_WB * Eigen::Quaterniond(Eigen::AngleAxisd(head, Eigen::Vector3d::UnitZ()));
  q.p_WH = q.p_WB + q.q_WB * vp.p_BH;
  return q;
}

}  // namespace asaa::sim::testing
