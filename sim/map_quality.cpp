#include "sim/map_quality.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace asaa::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kInf = std::numeric_limits<double>::infinity();

// one object in the form the distance needs
struct Solid {
  bool box = true;
  Eigen::Vector3d c_W = Eigen::Vector3d::Zero();  // centre (m)
  Eigen::Matrix3d R_OW = Eigen::Matrix3d::Identity();  // world to object axes (yaw about z)
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half extents (m)
  double radius = 0.0, half_height = 0.0;          // cylinder (m)
  double bound = 0.0;  // radius of a sphere about c_W holding the solid (m)
};

Solid SolidOf(const ObjectConfig& o) {
  Solid s;
  s.box = o.type == "box";
  s.c_W = o.position;
  s.R_OW = Eigen::AngleAxisd(o.yaw_deg * kPi / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose();
  if (s.box) {
    s.half = 0.5 * o.size;
    s.bound = s.half.norm();
  } else {
    s.radius = o.radius;
    s.half_height = 0.5 * o.height;
    s.bound = std::hypot(s.radius, s.half_height);
  }
  return s;
}

// exact signed distance to one solid (m), negative inside
double SolidDistance(const Solid& s, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d r = p_W - s.c_W;
  if (s.box) {
    // distance past each face pair, outside part plus (negative) inside part
    const Eigen::Vector3d q = (s.R_OW * r).cwiseAbs() - s.half;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
  // cylinder: the same in (radial, axial)
  const Eigen::Vector2d q(std::hypot(r.x(), r.y()) - s.radius, std::abs(r.z()) - s.half_height);
  return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
}

std::vector<Solid> SolidsOf(const WorldConfig& world) {
  std::vector<Solid> out;
  out.reserve(world.objects.size());
  for (const ObjectConfig& o : world.objects) out.push_back(SolidOf(o));
  return out;
}

// the solids whose bounding sphere comes within reach (m) of the box [lo, hi]
std::vector<Solid> SolidsNearBox(const std::vector<Solid>& all, const Eigen::Vector3d& lo,
                                 const Eigen::Vector3d& hi, double reach) {
  std::vector<Solid> out;
  for (const Solid& s : all) {
    const Eigen::Vector3d gap = (lo - s.c_W).cwiseMax(s.c_W - hi).cwiseMax(0.0);
    if (gap.norm() <= s.bound + reach) out.push_back(s);
  }
  return out;
}

// smallest signed distance over the solids, pruned by their bounding spheres:
// a solid whose sphere is farther than `cap` cannot bring the result under cap
double NearestDistance(const std::vector<Solid>& solids, const Eigen::Vector3d& p_W, double cap) {
  double best = kInf;
  for (const Solid& s : solids) {
    const double lower = (p_W - s.c_W).norm() - s.bound;
    if (lower > std::min(best, cap)) continue;
    best = std::min(best, SolidDistance(s, p_W));
  }
  return best;
}

}  // namespace

double StaticSignedDistance(const WorldConfig& world, const Eigen::Vector3d& p_W, bool with_ground) {
  double d = with_ground ? p_W.z() : kInf;
  for (const ObjectConfig& o : world.objects) d = std::min(d, SolidDistance(SolidOf(o), p_W));
  return d;
}

double MapQualitySample::Precision() const {
  return occupied == 0 ? 1.0 : static_cast<double>(occupied_near_truth) / occupied;
}

double MapQualitySample::Recall() const {
  return surface_seen == 0 ? std::numeric_limits<double>::quiet_NaN()
                           : static_cast<double>(surface_occupied) / surface_seen;
}

MapQualitySample MeasureMapQuality(const core::LocalMap& map, const WorldConfig& world,
                                   const Eigen::Vector3d& p_WB, double recall_radius_m,
                                   const VoxelFilter& in_view) {
  MapQualitySample out;
  const double res = map.Resolution();
  const std::vector<Solid> all = SolidsOf(world);

  // precision: every occupied voxel against the solids near the map's box
  const Eigen::Vector3d map_lo = map.OriginIndex().cast<double>() * res;
  const Eigen::Vector3d map_hi = map_lo + Eigen::Vector3d::Constant(map.Size() * res);
  const std::vector<Solid> near_map = SolidsNearBox(all, map_lo, map_hi, res);
  // distances beyond this are not told apart (only the maximum is reported)
  const double cap = map.Size() * res;
  map.ForEachOccupied([&](const Eigen::Vector3d& c_W) {
    ++out.occupied;
    const double d = std::min(c_W.z(), NearestDistance(near_map, c_W, cap));
    if (d <= res) ++out.occupied_near_truth;
    if (out.occupied == 1 || d > out.max_occupied_sdf_m) out.max_occupied_sdf_m = d;
  });

  // recall: the seen object-surface voxels within the radius (and in view)
  const Eigen::Vector3d r_box = Eigen::Vector3d::Constant(recall_radius_m);
  const std::vector<Solid> near_robot = SolidsNearBox(all, p_WB - r_box, p_WB + r_box, res);
  if (near_robot.empty()) return out;
  const Eigen::Vector3i lo = map.IndexOf(p_WB - r_box), hi = map.IndexOf(p_WB + r_box);
  const float threshold = static_cast<float>(map.Params().occupied_threshold);
  const double r2 = recall_radius_m * recall_radius_m;
  for (int iz = lo.z(); iz <= hi.z(); ++iz) {
    for (int iy = lo.y(); iy <= hi.y(); ++iy) {
      for (int ix = lo.x(); ix <= hi.x(); ++ix) {
        const Eigen::Vector3i i(ix, iy, iz);
        if (!map.ContainsIndex(i)) continue;
        const float l = map.LogOdds(i);
        if (l == 0.f) continue;  // never seen
        const Eigen::Vector3d c_W = map.CentreOf(i);
        if ((c_W - p_WB).squaredNorm() > r2) continue;
        if (std::abs(NearestDistance(near_robot, c_W, 0.5 * res)) > 0.5 * res) continue;
        if (in_view && !in_view(c_W)) continue;
        ++out.surface_seen;
        if (l > threshold) ++out.surface_occupied;
      }
    }
  }
  return out;
}

}  // namespace asaa::sim
