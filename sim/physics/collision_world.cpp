#include "sim/physics/collision_world.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <utility>

#include <btBulletCollisionCommon.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkEpaPenetrationDepthSolver.h>
#include <BulletCollision/NarrowPhaseCollision/btGjkPairDetector.h>
#include <BulletCollision/NarrowPhaseCollision/btPointCollector.h>
#include <BulletCollision/NarrowPhaseCollision/btVoronoiSimplexSolver.h>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
// no object to measure against: no value (JSON null, an empty CSV cell)
constexpr double kNoClearance = std::numeric_limits<double>::infinity();

btVector3 Bt(const Eigen::Vector3d& v) {
  return btVector3(static_cast<btScalar>(v.x()), static_cast<btScalar>(v.y()),
                   static_cast<btScalar>(v.z()));
}
Eigen::Vector3d Ei(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
btQuaternion Bt(const Eigen::Quaterniond& q) {
  return btQuaternion(static_cast<btScalar>(q.x()), static_cast<btScalar>(q.y()),
                      static_cast<btScalar>(q.z()), static_cast<btScalar>(q.w()));
}

// exact distance between two convex shapes (negative when they overlap)
double ConvexDistance(const btConvexShape* a, const btTransform& ta, const btConvexShape* b,
                      const btTransform& tb) {
  btVoronoiSimplexSolver simplex;
  btGjkEpaPenetrationDepthSolver epa;
  btGjkPairDetector gjk(a, b, &simplex, &epa);
  btGjkPairDetector::ClosestPointInput input;
  input.m_transformA = ta;
  input.m_transformB = tb;
  input.m_maximumDistanceSquared = BT_LARGE_FLOAT;
  btPointCollector out;
  gjk.getClosestPoints(input, out, nullptr);
  if (!out.m_hasResult) return kNoClearance;
  return out.m_distance;
}

// lower bound of the distance from a point to an AABB
double AabbDistance(const btVector3& p, const btVector3& lo, const btVector3& hi) {
  double d2 = 0.0;
  for (int k = 0; k < 3; ++k) {
    const double v = p[k];
    if (v < lo[k]) d2 += (lo[k] - v) * (lo[k] - v);
    if (v > hi[k]) d2 += (v - hi[k]) * (v - hi[k]);
  }
  return std::sqrt(d2);
}

}  // namespace

struct CollisionWorld::Impl {
  btDefaultCollisionConfiguration config;
  btCollisionDispatcher dispatcher{&config};
  btDbvtBroadphase broadphase;
  btCollisionWorld world{&dispatcher, &broadphase, &config};

  std::vector<std::unique_ptr<btCollisionShape>> shapes;
  std::vector<std::unique_ptr<btCollisionObject>> statics;  // index = object index
  std::vector<btVector3> static_lo, static_hi;
  std::unique_ptr<btCollisionObject> ground;

  std::vector<std::unique_ptr<btCapsuleShapeZ>> ped_shapes;
  std::vector<std::unique_ptr<btCollisionObject>> peds;  // index = slot
  std::vector<int> ped_ids;

  btCompoundShape robot_shape{false, 8};
  std::vector<std::unique_ptr<btConvexShape>> robot_children;
  btCollisionObject robot;
  double robot_radius = 0.0;

  ~Impl() {
    for (auto& o : peds) world.removeCollisionObject(o.get());
    for (auto& o : statics) world.removeCollisionObject(o.get());
    if (ground) world.removeCollisionObject(ground.get());
  }

  void AddRobotChild(std::unique_ptr<btConvexShape> s, const Eigen::Vector3d& p_B, double yaw) {
    s->setMargin(0.004f);
    btTransform t;
    t.setIdentity();
    t.setOrigin(Bt(p_B));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(yaw)));
    robot_shape.addChildShape(t, s.get());
    btVector3 lo, hi;
    s->getAabb(t, lo, hi);
    for (int k = 0; k < 8; ++k) {
      const btVector3 corner((k & 1) ? hi.x() : lo.x(), (k & 2) ? hi.y() : lo.y(),
                             (k & 4) ? hi.z() : lo.z());
      robot_radius = std::max(robot_radius, static_cast<double>(corner.length()));
    }
    robot_children.push_back(std::move(s));
  }

  // distance from the robot to one convex object
  double RobotDistance(const btConvexShape* other, const btTransform& t_other) const {
    const btTransform& t_robot = robot.getWorldTransform();
    double best = kNoClearance;
    for (int i = 0; i < robot_shape.getNumChildShapes(); ++i) {
      const auto* child = static_cast<const btConvexShape*>(robot_shape.getChildShape(i));
      const btTransform t_child = t_robot * robot_shape.getChildTransform(i);
      best = std::min(best, ConvexDistance(child, t_child, other, t_other));
    }
    return best;
  }

  template <typename Objects, typename Bounds>
  double Clearance(const Objects& objects, const Bounds& bounds) const {
    const btVector3 c = robot.getWorldTransform().getOrigin();
    std::vector<std::pair<double, int>> order;
    order.reserve(objects.size());
    for (size_t i = 0; i < objects.size(); ++i) {
      btVector3 lo, hi;
      bounds(i, &lo, &hi);
      order.emplace_back(AabbDistance(c, lo, hi) - robot_radius, static_cast<int>(i));
    }
    std::sort(order.begin(), order.end());
    double best = kNoClearance;
    for (const auto& [lb, i] : order) {
      if (lb >= best) break;
      const btCollisionObject* o = objects[static_cast<size_t>(i)].get();
      const auto* shape = static_cast<const btConvexShape*>(o->getCollisionShape());
      best = std::min(best, RobotDistance(shape, o->getWorldTransform()));
      if (best <= 0.0) return 0.0;
    }
    return std::max(0.0, best);
  }
};

CollisionWorld::CollisionWorld(const WorldConfig& world, const core::VehicleParams& vehicle,
                               const PhysicsParams& physics)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  // ground plane z = 0
  m.shapes.push_back(std::make_unique<btStaticPlaneShape>(btVector3(0, 0, 1), 0));
  m.ground = std::make_unique<btCollisionObject>();
  m.ground->setCollisionShape(m.shapes.back().get());
  m.ground->setUserIndex(static_cast<int>(ContactKind::kGround));
  m.ground->setUserIndex2(0);
  m.ground->setUserIndex3(0);
  m.world.addCollisionObject(m.ground.get());

  for (size_t i = 0; i < world.objects.size(); ++i) {
    const ObjectConfig& oc = world.objects[i];
    std::unique_ptr<btCollisionShape> shape;
    if (oc.type == ObjectType::kBox) {
      shape = std::make_unique<btBoxShape>(Bt(0.5 * oc.size));
    } else {
      shape = std::make_unique<btCylinderShapeZ>(
          btVector3(static_cast<btScalar>(oc.radius), static_cast<btScalar>(oc.radius),
                    static_cast<btScalar>(0.5 * oc.height)));
    }
    auto obj = std::make_unique<btCollisionObject>();
    obj->setCollisionShape(shape.get());
    btTransform t;
    t.setIdentity();
    t.setOrigin(Bt(oc.position));
    t.setRotation(btQuaternion(btVector3(0, 0, 1), static_cast<btScalar>(core::DegToRad(oc.yaw_deg))));
    obj->setWorldTransform(t);
    obj->setUserIndex(static_cast<int>(ContactKind::kStatic));
    obj->setUserIndex2(static_cast<int>(i));
    obj->setUserIndex3(static_cast<int>(i));
    btVector3 lo, hi;
    shape->getAabb(t, lo, hi);
    m.static_lo.push_back(lo);
    m.static_hi.push_back(hi);
    m.world.addCollisionObject(obj.get());
    m.shapes.push_back(std::move(shape));
    m.statics.push_back(std::move(obj));
  }

  // the robot: centre box, two crossing arms, four rotor discs, the head
  const double arm_w = 0.03;
  m.AddRobotChild(std::make_unique<btBoxShape>(btVector3(0.09f, 0.06f, 0.04f)), Eigen::Vector3d::Zero(), 0.0);
  for (const auto& [a, b] : {std::pair<int, int>{0, 1}, std::pair<int, int>{2, 3}}) {
    const Eigen::Vector3d pa(vehicle.rotor_x_m[a], vehicle.rotor_y_m[a], 0.0);
    const Eigen::Vector3d pb(vehicle.rotor_x_m[b], vehicle.rotor_y_m[b], 0.0);
    const Eigen::Vector3d d = pb - pa;
    m.AddRobotChild(std::make_unique<btBoxShape>(btVector3(static_cast<btScalar>(0.5 * d.norm()),
                                                           static_cast<btScalar>(0.5 * arm_w),
                                                           static_cast<btScalar>(0.5 * arm_w))),
                    0.5 * (pa + pb), std::atan2(d.y(), d.x()));
  }
  for (int i = 0; i < 4; ++i) {
    const double r = physics.rotor_radius_m;
    m.AddRobotChild(std::make_unique<btCylinderShapeZ>(
                        btVector3(static_cast<btScalar>(r), static_cast<btScalar>(r), 0.012f)),
                    Eigen::Vector3d(vehicle.rotor_x_m[i], vehicle.rotor_y_m[i], vehicle.rotor_height_m),
                    0.0);
  }
  m.AddRobotChild(std::make_unique<btBoxShape>(btVector3(0.04f, 0.06f, 0.025f)),
                  vehicle.p_BH + Eigen::Vector3d(0, 0, 0.02), 0.0);
  m.robot.setCollisionShape(&m.robot_shape);
  SetRobotPose(Eigen::Vector3d(0, 0, 1), Eigen::Quaterniond::Identity());
}

CollisionWorld::~CollisionWorld() = default;

double CollisionWorld::RobotBoundingRadius() const { return impl_->robot_radius; }

void CollisionWorld::SetRobotPose(const Eigen::Vector3d& p_WB, const Eigen::Quaterniond& q_WB) {
  btTransform t;
  t.setOrigin(Bt(p_WB));
  t.setRotation(Bt(q_WB));
  impl_->robot.setWorldTransform(t);
}

void CollisionWorld::SetPedestrians(const std::vector<PedestrianState>& peds) {
  Impl& m = *impl_;
  if (m.peds.empty() && !peds.empty()) {
    for (size_t i = 0; i < peds.size(); ++i) {
      const PedestrianState& p = peds[i];
      const double half_cyl = std::max(0.0, 0.5 * p.height_m - p.radius_m);
      m.ped_shapes.push_back(std::make_unique<btCapsuleShapeZ>(static_cast<btScalar>(p.radius_m),
                                                               static_cast<btScalar>(2.0 * half_cyl)));
      auto obj = std::make_unique<btCollisionObject>();
      obj->setCollisionShape(m.ped_shapes.back().get());
      obj->setCollisionFlags(obj->getCollisionFlags() | btCollisionObject::CF_KINEMATIC_OBJECT);
      obj->setUserIndex(static_cast<int>(ContactKind::kPedestrian));
      obj->setUserIndex3(static_cast<int>(i));
      m.world.addCollisionObject(obj.get());
      m.peds.push_back(std::move(obj));
      m.ped_ids.push_back(p.id);
    }
  }
  if (peds.size() != m.peds.size()) std::abort();  // the slot count is fixed
  for (size_t i = 0; i < peds.size(); ++i) {
    const PedestrianState& p = peds[i];
    btTransform t;
    t.setIdentity();
    t.setOrigin(btVector3(static_cast<btScalar>(p.p_W.x()), static_cast<btScalar>(p.p_W.y()),
                          static_cast<btScalar>(0.5 * p.height_m)));
    m.peds[i]->setWorldTransform(t);
    m.peds[i]->setUserIndex2(p.id);
    m.ped_ids[i] = p.id;
    m.world.updateSingleAabb(m.peds[i].get());  // the static objects never move
  }
}

namespace {

struct RobotContactCallback : btCollisionWorld::ContactResultCallback {
  const btCollisionObject* robot = nullptr;
  const btCollisionObject* skip = nullptr;  // an object that cannot touch the robot
  std::vector<ContactPoint>* out = nullptr;

  bool needsCollision(btBroadphaseProxy* proxy) const override {
    if (skip != nullptr && proxy->m_clientObject == skip) return false;
    return ContactResultCallback::needsCollision(proxy);
  }

  btScalar addSingleResult(btManifoldPoint& cp, const btCollisionObjectWrapper* w0, int, int,
                           const btCollisionObjectWrapper* w1, int, int) override {
    if (cp.getDistance() >= 0) return 0;
    const bool robot_is_a = w0->getCollisionObject() == robot;
    const btCollisionObject* other = robot_is_a ? w1->getCollisionObject() : w0->getCollisionObject();
    ContactPoint c;
    c.kind = static_cast<ContactKind>(other->getUserIndex());
    c.other_id = other->getUserIndex2();
    c.other_index = other->getUserIndex3();
    // m_normalWorldOnB points from B towards A
    const Eigen::Vector3d n = Ei(cp.m_normalWorldOnB).normalized();
    c.n_W = robot_is_a ? n : Eigen::Vector3d(-n);
    c.p_W = Ei(robot_is_a ? cp.getPositionWorldOnA() : cp.getPositionWorldOnB());
    c.penetration_m = -static_cast<double>(cp.getDistance());
    out->push_back(c);
    return 0;
  }
};

}  // namespace

void CollisionWorld::RobotContacts(std::vector<ContactPoint>* out) const {
  Impl& m = *impl_;
  out->clear();
  RobotContactCallback cb;
  cb.robot = &m.robot;
  cb.out = out;
  // the ground plane's box is unbounded, so the broadphase always pairs it
  // with the robot: skip the narrowphase when the robot's box (margins
  // included) is wholly above z = 0, where nothing can penetrate it
  btVector3 lo, hi;
  m.robot_shape.getAabb(m.robot.getWorldTransform(), lo, hi);
  if (lo.z() > 0) cb.skip = m.ground.get();
  m.world.contactTest(&m.robot, cb);
}

double CollisionWorld::StaticClearance() const {
  const Impl& m = *impl_;
  return m.Clearance(m.statics, [&m](size_t i, btVector3* lo, btVector3* hi) {
    *lo = m.static_lo[i];
    *hi = m.static_hi[i];
  });
}

double CollisionWorld::PedestrianClearance() const {
  const Impl& m = *impl_;
  return m.Clearance(m.peds, [&m](size_t i, btVector3* lo, btVector3* hi) {
    m.peds[i]->getCollisionShape()->getAabb(m.peds[i]->getWorldTransform(), *lo, *hi);
  });
}

double CollisionWorld::RayCast(const Eigen::Vector3d& from_W, const Eigen::Vector3d& to_W) const {
  btCollisionWorld::ClosestRayResultCallback cb(Bt(from_W), Bt(to_W));
  impl_->world.rayTest(Bt(from_W), Bt(to_W), cb);
  if (!cb.hasHit()) return -1.0;
  return cb.m_closestHitFraction * (to_W - from_W).norm();
}

}  // namespace asaa::sim
