// Social force pedestrians on the street: speeds, no overlaps, routes, seeds.
#include "sim/physics/pedestrians.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <gtest/gtest.h>

#include "sim/config/yaml_config.hpp"
#include "core/units.hpp"
#include "tests/testing/sanitizer.hpp"

namespace asaa::sim {
namespace {

WorldConfig Street(double density) {
  return config::LoadYamlFile<WorldConfig>(std::string(ASAA_SOURCE_DIR) + "/worlds/street.yaml",
                                           {"density_scale=" + std::to_string(density)});
}

constexpr double kDt = 0.01;  // 100 Hz, the default pedestrian rate

// distance from p to the footprint of a static object
double FootprintDistance(const ObjectConfig& o, const Eigen::Vector2d& p) {
  const Eigen::Vector2d d = p - o.position.head<2>();
  if (o.type == ObjectType::kCylinder) return std::max(0.0, d.norm() - o.radius);
  const double yaw = core::DegToRad(o.yaw_deg);
  const double lx = std::cos(yaw) * d.x() + std::sin(yaw) * d.y();
  const double ly = -std::sin(yaw) * d.x() + std::cos(yaw) * d.y();
  const double ex = std::max(0.0, std::abs(lx) - 0.5 * o.size.x());
  const double ey = std::max(0.0, std::abs(ly) - 0.5 * o.size.y());
  return std::hypot(ex, ey);
}

TEST(Pedestrians, DenseStreetFor120s) {
  const WorldConfig world = Street(2.0);
  PhysicsParams physics;
  Pedestrians peds(world, physics, 11);
  const size_t n = peds.States().size();
  ASSERT_EQ(n, 60u);
  double min_ratio = 1e9;     // centre distance / sum of radii, over all pairs and steps
  double min_wall = 1e9;      // footprint distance / radius (objects reaching below 1.8 m)
  double max_speed_ratio = 0;  // speed / desired speed
  double speed_sum = 0.0;
  long speed_n = 0;
  double vx_east = 0.0, vx_west = 0.0;
  std::set<int> ids;
  // every step checked; every 4th under the sanitizers (whose job is memory errors)
  const int check_every = asaa::testing::kSanitized ? 4 : 1;
  for (int k = 0; k < 12000; ++k) {
    peds.Step(kDt);
    if (k % check_every != 0) continue;
    const auto& s = peds.States();
    for (size_t i = 0; i < n; ++i) {
      if (std::abs(s[i].p_W.x()) > 1e5) continue;  // waiting to respawn
      ids.insert(s[i].id);
      const double v = s[i].v_W.norm();
      max_speed_ratio = std::max(max_speed_ratio, v / peds.DesiredSpeed(i));
      EXPECT_GE(peds.DesiredSpeed(i), 0.5);
      EXPECT_LE(peds.DesiredSpeed(i), 1.5);
      speed_sum += v;
      ++speed_n;
      (peds.Group(i) == 0 ? vx_east : vx_west) += s[i].v_W.x();
      for (size_t j = i + 1; j < n; ++j) {
        if (std::abs(s[j].p_W.x()) > 1e5) continue;
        min_ratio = std::min(min_ratio, (s[i].p_W - s[j].p_W).norm() / (s[i].radius_m + s[j].radius_m));
      }
      for (const ObjectConfig& o : world.objects) {
        const double z_min = o.position.z() - 0.5 * (o.type == ObjectType::kBox ? o.size.z() : o.height);
        if (z_min < 1.8) min_wall = std::min(min_wall, FootprintDistance(o, s[i].p_W) / s[i].radius_m);
      }
    }
  }
  // no two overlap: centre distance never below 0.9 times the sum of radii
  EXPECT_GE(min_ratio, 0.9);
  // nobody walks through walls, benches or poles (same tolerance)
  EXPECT_GE(min_wall, 0.9);
  // speeds stay within the cap and walking speeds are in range on average
  EXPECT_LE(max_speed_ratio, physics.ped_speed_cap + 1e-9);
  const double mean_speed = speed_sum / static_cast<double>(speed_n);
  EXPECT_GT(mean_speed, 0.5);
  EXPECT_LT(mean_speed, 1.5);
  // routes followed: both ways, people arrive and respawn, nobody leaves the street
  EXPECT_GT(vx_east, 0.0);
  EXPECT_LT(vx_west, 0.0);
  EXPECT_GE(peds.GoalsReached(), 60);
  EXPECT_EQ(peds.LeftBounds(), 0);
  EXPECT_GE(ids.size(), n + static_cast<size_t>(peds.GoalsReached()) - 2);
}

TEST(Pedestrians, SpreadAlongTheStreetAtStart) {
  const WorldConfig world = Street(1.0);
  Pedestrians peds(world, PhysicsParams{}, 2);
  ASSERT_EQ(peds.States().size(), 30u);
  int west_half = 0, east_half = 0;
  for (const auto& s : peds.States()) (s.p_W.x() < 25.0 ? west_half : east_half)++;
  EXPECT_GE(west_half, 8);
  EXPECT_GE(east_half, 8);
}

std::vector<double> CrowdTrace(std::uint64_t seed) {
  Pedestrians peds(Street(1.0), PhysicsParams{}, seed);
  std::vector<double> out;
  for (int k = 0; k < 3000; ++k) {
    peds.Step(kDt);
    for (const auto& s : peds.States()) {
      out.push_back(s.p_W.x());
      out.push_back(s.p_W.y());
      out.push_back(s.id);
    }
  }
  return out;
}

TEST(Pedestrians, SameSeedSameCrowdDifferentSeedDifferentCrowd) {
  const std::vector<double> a = CrowdTrace(4);
  const std::vector<double> b = CrowdTrace(4);
  const std::vector<double> c = CrowdTrace(5);
  EXPECT_EQ(a, b);  // bit-identical
  EXPECT_NE(a, c);
}

}  // namespace
}  // namespace asaa::sim
