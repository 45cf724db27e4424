// The map-quality meter: analytic signed distances, and precision and recall
// of hand-written maps.

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "core/map/local_map.hpp"
#include "sim/meters/map_quality.hpp"
#include "sim/config/world_config.hpp"
#include "core/units.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
constexpr double kRes = 0.12;

ObjectConfig Box(const Eigen::Vector3d& c, const Eigen::Vector3d& size, double yaw_deg = 0.0) {
  ObjectConfig o;
  o.type = ObjectType::kBox;
  o.position = c;
  o.size = size;
  o.yaw_deg = yaw_deg;
  return o;
}

ObjectConfig Cylinder(const Eigen::Vector3d& c, double radius, double height) {
  ObjectConfig o;
  o.type = ObjectType::kCylinder;
  o.position = c;
  o.radius = radius;
  o.height = height;
  return o;
}

TEST(StaticSignedDistance, BoxRotatedByYaw) {
  WorldConfig w;
  const Eigen::Vector3d c(2.0, 1.0, 0.5);
  w.objects.push_back(Box(c, Eigen::Vector3d(2.0, 1.0, 1.0), 30.0));
  const Eigen::Matrix3d R = Eigen::AngleAxisd(core::DegToRad(30.0), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  // in the box's axes: past the +x face, past the x-y edge, inside near the +x face, above the top
  EXPECT_NEAR(StaticSignedDistance(w, c + R * Eigen::Vector3d(1.3, 0.0, 0.0), false), 0.3, 1e-12);
  EXPECT_NEAR(StaticSignedDistance(w, c + R * Eigen::Vector3d(1.3, 0.9, 0.0), false), 0.5, 1e-12);
  EXPECT_NEAR(StaticSignedDistance(w, c + R * Eigen::Vector3d(0.9, 0.0, 0.1), false), -0.1, 1e-12);
  EXPECT_NEAR(StaticSignedDistance(w, c + R * Eigen::Vector3d(-0.2, 0.3, 0.7), false), 0.2, 1e-12);
  // the unrotated reading would be wrong: world +x past the face is not 0.3 away
  EXPECT_GT(std::abs(StaticSignedDistance(w, c + Eigen::Vector3d(1.3, 0.0, 0.0), false) - 0.3), 0.05);
}

TEST(StaticSignedDistance, CylinderSideTopCapAndInside) {
  WorldConfig w;
  w.objects.push_back(Cylinder(Eigen::Vector3d(0.0, 0.0, 1.0), 0.5, 2.0));  // z in [0, 2]
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.6, 0.8, 1.0), false), 0.5, 1e-12);   // side
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.2, 0.0, 2.3), false), 0.3, 1e-12);   // top cap
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.8, 0.0, 2.4), false), 0.5, 1e-12);   // rim
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.1, 0.0, 1.0), false), -0.4, 1e-12);  // inside, side nearest
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.0, 0.0, 1.9), false), -0.1, 1e-12);  // inside, cap nearest
}

TEST(StaticSignedDistance, GroundIsTheHalfSpaceBelowZero) {
  WorldConfig w;
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(3.0, -2.0, 0.7), true), 0.7, 1e-12);
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(3.0, -2.0, -0.2), true), -0.2, 1e-12);
  EXPECT_TRUE(std::isinf(StaticSignedDistance(w, Eigen::Vector3d(3.0, -2.0, 0.7), false)));
  // the nearer of the ground and an object
  w.objects.push_back(Box(Eigen::Vector3d(0.0, 0.0, 2.0), Eigen::Vector3d(1.0, 1.0, 1.0)));
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.0, 0.0, 0.6), true), 0.6, 1e-12);
  EXPECT_NEAR(StaticSignedDistance(w, Eigen::Vector3d(0.0, 0.0, 1.2), true), 0.3, 1e-12);
}

// a box whose faces lie on planes of voxel centres (centres at (i + 1/2) res)
struct BoxScene {
  Eigen::Vector3i lo{4, -4, 2}, hi{10, 3, 10};  // voxel indices of the face voxels' extremes
  WorldConfig world;
  core::LocalMap map{core::MapParams{}};
  Eigen::Vector3d p_WB{0.06, 0.06, 0.78};

  BoxScene() {
    const Eigen::Vector3d c_lo = (lo.cast<double>().array() + 0.5).matrix() * kRes;
    const Eigen::Vector3d c_hi = (hi.cast<double>().array() + 0.5).matrix() * kRes;
    world.objects.push_back(Box(0.5 * (c_lo + c_hi), c_hi - c_lo));
    map.Recenter(p_WB);
  }
  // calls f with the centre of every voxel whose centre lies on the box's surface
  template <typename F>
  void ForEachFaceVoxel(F f) const {
    for (int z = lo.z(); z <= hi.z(); ++z)
      for (int y = lo.y(); y <= hi.y(); ++y)
        for (int x = lo.x(); x <= hi.x(); ++x) {
          const Eigen::Vector3i i(x, y, z);
          if ((i.array() == lo.array()).any() || (i.array() == hi.array()).any()) f(map.CentreOf(i));
        }
  }
};

TEST(MapQuality, VoxelsOnTheFacesArePreciseAndOneOffTheSurfaceIsNot) {
  BoxScene s;
  int n = 0;
  s.ForEachFaceVoxel([&](const Eigen::Vector3d& c) {
    s.map.SetOccupied(c, true);
    ++n;
  });
  ASSERT_GT(n, 200);
  MapQualitySample q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.occupied, n);
  EXPECT_EQ(q.occupied_near_truth, n);
  EXPECT_DOUBLE_EQ(q.Precision(), 1.0);
  EXPECT_NEAR(q.max_occupied_sdf_m, 0.0, 1e-9);

  // one voxel three voxels off the -x face, well above the ground
  s.map.SetOccupied(s.map.CentreOf(Eigen::Vector3i(s.lo.x() - 3, 0, 6)), true);
  q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.occupied, n + 1);
  EXPECT_EQ(q.occupied_near_truth, n);
  EXPECT_DOUBLE_EQ(q.Precision(), static_cast<double>(n) / (n + 1));
  EXPECT_NEAR(q.max_occupied_sdf_m, 3 * kRes, 1e-9);

  // one far above everything: the largest distance is clamped
  s.map.SetOccupied(s.map.CentreOf(Eigen::Vector3i(0, 0, 30)), true);
  q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.occupied_near_truth, n);
  EXPECT_DOUBLE_EQ(q.max_occupied_sdf_m, kMaxSdfCapM);
}

TEST(MapQuality, GroundVoxelsArePreciseButNotSurface) {
  BoxScene s;
  // a ground patch (centres at z = res / 2) away from the box
  for (int x = -8; x <= -4; ++x) s.map.SetOccupied(s.map.CentreOf(Eigen::Vector3i(x, 0, 0)), true);
  const MapQualitySample q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.occupied, 5);
  EXPECT_EQ(q.occupied_near_truth, 5);
  EXPECT_EQ(q.surface_seen, 0);
  EXPECT_TRUE(std::isnan(q.Recall()));
}

TEST(MapQuality, RecallCountsOnlySeenSurfaceVoxels) {
  BoxScene s;
  // only the -x face seen: the rest of the surface is unknown and not counted
  int face = 0;
  s.ForEachFaceVoxel([&](const Eigen::Vector3d& c) {
    if (s.map.IndexOf(c).x() == s.lo.x()) {
      s.map.SetOccupied(c, true);
      ++face;
    }
  });
  MapQualitySample q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.surface_seen, face);
  EXPECT_EQ(q.surface_occupied, face);
  EXPECT_DOUBLE_EQ(q.Recall(), 1.0);

  // the whole surface, then three of its voxels seen free
  int n = 0;
  s.ForEachFaceVoxel([&](const Eigen::Vector3d& c) {
    s.map.SetOccupied(c, true);
    ++n;
  });
  for (int z : {4, 5, 6}) s.map.SetOccupied(s.map.CentreOf(Eigen::Vector3i(s.lo.x(), 0, z)), false);
  q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0);
  EXPECT_EQ(q.surface_seen, n);
  EXPECT_EQ(q.surface_occupied, n - 3);
  EXPECT_DOUBLE_EQ(q.Recall(), static_cast<double>(n - 3) / n);
  // free voxels next to the surface (one voxel outside it) are not surface voxels
  s.map.SetOccupied(s.map.CentreOf(Eigen::Vector3i(s.lo.x() - 1, 0, 6)), false);
  EXPECT_EQ(MeasureMapQuality(s.map, s.world, s.p_WB, 2.0).surface_seen, n);

  // a small radius, and a filter, restrict the count
  EXPECT_LT(MeasureMapQuality(s.map, s.world, s.p_WB, 0.6).surface_seen, face);
  const double x_face = s.map.CentreOf(s.lo).x();
  q = MeasureMapQuality(s.map, s.world, s.p_WB, 2.0,
                        [&](const Eigen::Vector3d& c) { return c.x() < x_face + 0.5 * kRes; });
  EXPECT_EQ(q.surface_seen, face);
  EXPECT_EQ(q.surface_occupied, face - 3);
}

TEST(MapQuality, AgreesWithABruteForceCountOnRandomScenes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < asaa::testing::Trials(5, 2); ++trial) {
    WorldConfig w;
    for (int k = 0; k < 30; ++k) {
      const Eigen::Vector3d c(4.0 * u(rng), 4.0 * u(rng), 1.0 + 0.8 * u(rng));
      if (k % 2 == 0) {
        w.objects.push_back(Box(c, Eigen::Vector3d(0.8 + 0.6 * u(rng), 0.8 + 0.6 * u(rng), 1.2), 180.0 * u(rng)));
      } else {
        w.objects.push_back(Cylinder(c, 0.3 + 0.2 * u(rng), 1.5));
      }
    }
    const Eigen::Vector3d p_WB(0.3 * u(rng), 0.3 * u(rng), 1.5);
    core::LocalMap map{core::MapParams{}};
    map.Recenter(p_WB);
    // random voxels near the surfaces (and some anywhere), occupied or free
    for (int k = 0; k < 40000; ++k) {
      const double reach = k % 2 == 0 ? 3.8 : 2.2;  // the whole map, or about the recall ball
      const Eigen::Vector3d p = p_WB + Eigen::Vector3d(reach * u(rng), reach * u(rng), 1.5 * u(rng));
      const double d = StaticSignedDistance(w, map.CentreOf(map.IndexOf(p)), true);
      if (std::abs(d) < 0.3 || k % 10 == 0) map.SetOccupied(p, u(rng) > -0.4);
    }
    const auto in_view = [&](const Eigen::Vector3d& c) { return c.x() > p_WB.x(); };
    const MapQualitySample q = MeasureMapQuality(map, w, p_WB, 2.0, in_view);

    MapQualitySample ref;
    const Eigen::Vector3i o = map.OriginIndex();
    for (int z = 0; z < map.Size(); ++z)
      for (int y = 0; y < map.Size(); ++y)
        for (int x = 0; x < map.Size(); ++x) {
          const Eigen::Vector3i i = o + Eigen::Vector3i(x, y, z);
          const float l = map.LogOdds(i);
          const Eigen::Vector3d c = map.CentreOf(i);
          const bool occ = l > static_cast<float>(map.Params().occupied_threshold);
          if (occ) {
            ++ref.occupied;
            if (StaticSignedDistance(w, c, true) <= kRes) ++ref.occupied_near_truth;
          }
          if (l != 0.f && (c - p_WB).norm() <= 2.0 && std::abs(StaticSignedDistance(w, c, false)) <= 0.5 * kRes &&
              in_view(c)) {
            ++ref.surface_seen;
            if (occ) ++ref.surface_occupied;
          }
        }
    ASSERT_GT(ref.surface_seen, 50) << "trial " << trial;
    ASSERT_LT(ref.occupied_near_truth, ref.occupied) << "trial " << trial;
    EXPECT_EQ(q.occupied, ref.occupied) << "trial " << trial;
    EXPECT_EQ(q.occupied_near_truth, ref.occupied_near_truth) << "trial " << trial;
    EXPECT_EQ(q.surface_seen, ref.surface_seen) << "trial " << trial;
    EXPECT_EQ(q.surface_occupied, ref.surface_occupied) << "trial " << trial;
  }
}

}  // namespace
}  // namespace asaa::sim
