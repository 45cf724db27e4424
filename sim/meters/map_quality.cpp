#include "sim/meters/map_quality.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// one object in the form the distance needs
struct Solid {
  bool box = true;
  Eigen::Vector3d c_W = Eigen::Vector3d::Zero();  // centre (m)
  Eigen::Matrix3d R_OW = Eigen::Matrix3d::Identity();  // world to object axes (yaw about z)
  Eigen::Vector3d half = Eigen::Vector3d::Zero();  // box: half extents (m)
  double radius = 0.0, half_height = 0.0;          // cylinder (m)
  Eigen::Vector3d lo_W = Eigen::Vector3d::Zero(), hi_W = Eigen::Vector3d::Zero();  // world AABB (m)
};

Solid SolidOf(const ObjectConfig& o) {
  Solid s;
  s.box = o.type == ObjectType::kBox;
  s.c_W = o.position;
  s.R_OW = Eigen::AngleAxisd(core::DegToRad(o.yaw_deg), Eigen::Vector3d::UnitZ()).toRotationMatrix().transpose();
  Eigen::Vector3d extent_W;
  if (s.box) {
    s.half = 0.5 * o.size;
    extent_W = s.R_OW.transpose().cwiseAbs() * s.half;
  } else {
    s.radius = o.radius;
    s.half_height = 0.5 * o.height;
    extent_W = Eigen::Vector3d(s.radius, s.radius, s.half_height);
  }
  s.lo_W = s.c_W - extent_W;
  s.hi_W = s.c_W + extent_W;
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

// distance from p_W to a solid's AABB: a lower bound of its signed distance
double BoxLowerBound(const Solid& s, const Eigen::Vector3d& p_W) {
  return (s.lo_W - p_W).cwiseMax(p_W - s.hi_W).cwiseMax(0.0).norm();
}

// smallest signed distance over some solids, starting from `best`; a solid
// whose AABB is farther than min(best, cap) is skipped: p_W is outside it, its
// distance is at least that far, so it changes neither the result nor whether
// the result is under cap (a point inside an AABB is never skipped)
double NearestDistance(const std::vector<Solid>& solids, const std::vector<int>& ids, const Eigen::Vector3d& p_W,
                       double cap, double best) {
  for (int k : ids) {
    const Solid& s = solids[static_cast<size_t>(k)];
    const double lower = BoxLowerBound(s, p_W);
    if (lower > 0.0 && lower > std::min(best, cap)) continue;
    best = std::min(best, SolidDistance(s, p_W));
  }
  return best;
}

// solids bucketed by columns of the ground plane: each column lists the solids
// whose AABB comes within `reach` of it, so that any solid closer than reach to
// a point is in the point's column
class SolidColumns {
 public:
  SolidColumns(const std::vector<Solid>& solids, const Eigen::Vector2d& lo, double cell, int n, double reach)
      : lo_(lo), cell_(cell), n_(n), ids_(static_cast<size_t>(n) * n) {
    for (size_t k = 0; k < solids.size(); ++k) {
      const Solid& s = solids[k];
      const Eigen::Array2d fa = ((s.lo_W.head<2>() - lo_).array() - reach) / cell_;
      const Eigen::Array2d fb = ((s.hi_W.head<2>() - lo_).array() + reach) / cell_;
      const int x0 = std::max(0, static_cast<int>(std::floor(fa.x()))), x1 = std::min(n_ - 1, static_cast<int>(std::floor(fb.x())));
      const int y0 = std::max(0, static_cast<int>(std::floor(fa.y()))), y1 = std::min(n_ - 1, static_cast<int>(std::floor(fb.y())));
      for (int y = y0; y <= y1; ++y)
        for (int x = x0; x <= x1; ++x) ids_[static_cast<size_t>(y) * n_ + x].push_back(static_cast<int>(k));
    }
  }
  // the solids of the column holding p_W (none outside the grid)
  [[nodiscard]] const std::vector<int>& At(const Eigen::Vector3d& p_W) const {
    const int x = static_cast<int>(std::floor((p_W.x() - lo_.x()) / cell_));
    const int y = static_cast<int>(std::floor((p_W.y() - lo_.y()) / cell_));
    if (x < 0 || y < 0 || x >= n_ || y >= n_) return none_;
    return ids_[static_cast<size_t>(y) * n_ + x];
  }

 private:
  Eigen::Vector2d lo_;
  double cell_;
  int n_;
  std::vector<std::vector<int>> ids_;  // (n x n) solid indices per column, x fastest
  std::vector<int> none_;
};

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
                                   const VoxelFilter& in_view, const VoxelFilter& is_walker) {
  MapQualitySample out;
  const double res = map.Resolution();
  std::vector<Solid> solids;
  solids.reserve(world.objects.size());
  for (const ObjectConfig& o : world.objects) solids.push_back(SolidOf(o));

  // columns of 8 x 8 voxels over the map, listing the solids within one voxel
  // edge and within the cap of max_occupied_sdf_m
  constexpr int kColumnVoxels = 8;
  const Eigen::Vector3d map_lo = map.OriginIndex().cast<double>() * res;
  const int n_columns = (map.Size() + kColumnVoxels - 1) / kColumnVoxels;
  const Eigen::Vector2d grid_lo = map_lo.head<2>();
  const SolidColumns near(solids, grid_lo, kColumnVoxels * res, n_columns, res);
  const SolidColumns within_cap(solids, grid_lo, kColumnVoxels * res, n_columns, kMaxSdfCapM);

  // precision: every occupied voxel; a solid within res is in its near column,
  // the distance of the rest (for max_occupied_sdf_m) is exact up to the cap
  map.ForEachOccupied([&](const Eigen::Vector3d& c_W) {
    ++out.occupied;
    double d = NearestDistance(solids, near.At(c_W), c_W, res, c_W.z());
    if (d <= res) {
      ++out.occupied_near_truth;
    } else {
      d = std::min(NearestDistance(solids, within_cap.At(c_W), c_W, kMaxSdfCapM, d), kMaxSdfCapM);
      if (is_walker && is_walker(c_W)) {
        ++out.false_pedestrian;
      } else if (d <= kNearStaticM) {
        ++out.false_near_static;
      } else {
        ++out.false_floating;
      }
    }
    if (out.occupied == 1 || d > out.max_occupied_sdf_m) out.max_occupied_sdf_m = d;
  });

  // recall: the seen object-surface voxels within the radius (and in view)
  const Eigen::Vector3d r_box = Eigen::Vector3d::Constant(recall_radius_m);
  const Eigen::Vector3i lo = map.IndexOf(p_WB - r_box).cwiseMax(map.OriginIndex());
  const Eigen::Vector3i hi =
      map.IndexOf(p_WB + r_box).cwiseMin(map.OriginIndex() + Eigen::Vector3i::Constant(map.Size() - 1));
  const float threshold = static_cast<float>(map.Params().occupied_threshold);
  const double r2 = recall_radius_m * recall_radius_m;
  for (int iz = lo.z(); iz <= hi.z(); ++iz) {
    for (int iy = lo.y(); iy <= hi.y(); ++iy) {
      for (int ix = lo.x(); ix <= hi.x(); ++ix) {
        const Eigen::Vector3i i(ix, iy, iz);
        const float l = map.LogOdds(i);
        if (l == 0.f) continue;  // never seen
        const Eigen::Vector3d c_W = map.CentreOf(i);
        if ((c_W - p_WB).squaredNorm() > r2) continue;
        // a solid within res / 2 is in the column; one deeper inside is too
        const std::vector<int>& ids = near.At(c_W);
        if (ids.empty()) continue;
        if (std::abs(NearestDistance(solids, ids, c_W, 0.5 * res, kInf)) > 0.5 * res) continue;
        if (in_view && !in_view(c_W)) continue;
        ++out.surface_seen;
        if (l > threshold) ++out.surface_occupied;
      }
    }
  }
  return out;
}

}  // namespace asaa::sim
