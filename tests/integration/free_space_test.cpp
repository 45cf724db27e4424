// The map's two free-space rules (map.free_space) on the frames of a real
// street flight: the closed loop flies scenarios/street.yaml (OSMesa depth,
// the default stereo noise model, pedestrians) and records every depth image
// the robot receives with the true camera pose at its capture time
// (sim::CameraPoseFromQuad at the physics step of stamp - capture delay) and
// boxes of clear_box_m on the true pedestrians within the detector's range,
// centred at half their height (as the tracker places them); the same frames
// then go into two maps, "rays" and "projective", which are compared voxel by
// voxel. The hit rule is the same in both, so what differs is the free space
// and the occupancy it erodes.

#include <algorithm>
#include <cmath>
#include <deque>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/map/local_map.hpp"
#include "scenarios/episode.hpp"
#include "tests/core/map/box_scene.hpp"
#include "sim/sensors/sensors.hpp"

namespace asaa {
namespace {

constexpr double kFlightS = 6.0;  // simulated flight (s)

struct Frame {
  core::DepthImage depth;
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  std::vector<Eigen::AlignedBox3d> exclusion_W;
};

// the truth at one physics step
struct Truth {
  double t_s = 0.0;
  Eigen::Isometry3d T_WC = Eigen::Isometry3d::Identity();
  std::vector<Eigen::AlignedBox3d> boxes_W;
};

std::vector<Frame> StreetFrames(core::MapParams* map_params) {
  const auto sc = scenarios::LoadScenario("scenarios/street.yaml");
  *map_params = sc.config.robot.map;
  std::vector<Frame> frames;
  std::deque<Truth> recent;  // the last steps' truth, newest last
  scenarios::EpisodeOptions o;
  o.seed = 1;
  o.duration_s = kFlightS;
  o.observer = [&](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
    const sim::LoopSetup& setup = loop.setup();
    Truth now;
    now.t_s = loop.Time();
    now.T_WC = sim::CameraPoseFromQuad(loop.world().Quad(), setup.vehicle);
    const Eigen::Vector3d half = 0.5 * setup.robot.map.clear_box_m;
    for (const sim::PedestrianState& p : loop.world().Pedestrians()) {
      const Eigen::Vector3d c(p.p_W.x(), p.p_W.y(), 0.5 * p.height_m);
      if ((c.head<2>() - now.T_WC.translation().head<2>()).norm() > setup.sensors.detector.max_range_m) continue;
      now.boxes_W.emplace_back(c - half, c + half);
    }
    recent.push_back(std::move(now));
    if (recent.size() > 200) recent.pop_front();
    for (const core::DepthImage& img : loop.StepMessages().depth_images) {
      const double t_capture = img.stamp_s - setup.rates.image_delay_s;
      const auto nearest = std::min_element(recent.begin(), recent.end(), [&](const Truth& a, const Truth& b) {
        return std::abs(a.t_s - t_capture) < std::abs(b.t_s - t_capture);
      });
      frames.push_back({img, nearest->T_WC, nearest->boxes_W});
    }
  };
  const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
  EXPECT_EQ(m.status, "ok") << m.failure_reason;
  return frames;
}

struct Agreement {
  int occ_rays = 0, occ_proj = 0, occ_both = 0;
  int free_rays = 0, free_proj = 0, free_both = 0;
  int proj_free_rays_occ = 0;  // observed free in projective, occupied in rays
  [[nodiscard]] double OccupiedJaccard() const {
    return static_cast<double>(occ_both) / std::max(1, occ_rays + occ_proj - occ_both);
  }
  [[nodiscard]] double FreeJaccard() const {
    return static_cast<double>(free_both) / std::max(1, free_rays + free_proj - free_both);
  }
};

Agreement Compare(const core::LocalMap& rays, const core::LocalMap& proj) {
  Agreement a;
  const core::MapParams& p = rays.Params();
  const auto occ = [&](float l) { return l > static_cast<float>(p.occupied_threshold); };
  const auto fre = [&](float l) { return l < static_cast<float>(p.free_threshold); };
  EXPECT_EQ(rays.OriginIndex(), proj.OriginIndex());
  core::testing::ForEachWindowVoxel(rays, [&](const Eigen::Vector3i& i) {
    const float lr = rays.LogOdds(i), lp = proj.LogOdds(i);
    a.occ_rays += occ(lr);
    a.occ_proj += occ(lp);
    a.occ_both += occ(lr) && occ(lp);
    a.free_rays += fre(lr);
    a.free_proj += fre(lp);
    a.free_both += fre(lr) && fre(lp);
    a.proj_free_rays_occ += fre(lp) && occ(lr);
  });
  return a;
}

TEST(FreeSpace, ProjectiveAgreesWithRaysOnRealStreetFrames) {
  core::MapParams params;
  const std::vector<Frame> frames = StreetFrames(&params);
  ASSERT_GE(frames.size(), static_cast<size_t>(25 * kFlightS));
  params.free_space = core::FreeSpace::kRays;
  core::LocalMap rays(params);
  params.free_space = core::FreeSpace::kProjective;
  core::LocalMap proj(params);
  double projected = 0.0, ends = 0.0;
  // the maps compared every second and at the end of the flight
  Agreement last;
  double worst_occ_j = 1.0, worst_free_j = 1.0, worst_eroded = 0.0;
  for (size_t k = 0; k < frames.size(); ++k) {
    const Frame& f = frames[k];
    for (core::LocalMap* m : {&rays, &proj}) {
      m->Recenter(f.T_WC.translation());
      m->InsertDepth(f.depth, f.T_WC, f.exclusion_W);
    }
    ASSERT_EQ(rays.LastInsertedEnds(), proj.LastInsertedEnds()) << k;
    projected += static_cast<double>(proj.LastProjectedVoxels());
    ends += static_cast<double>(rays.LastInsertedEnds());
    if ((k + 1) % 30 != 0 && k + 1 != frames.size()) continue;
    last = Compare(rays, proj);
    worst_occ_j = std::min(worst_occ_j, last.OccupiedJaccard());
    worst_free_j = std::min(worst_free_j, last.FreeJaccard());
    worst_eroded = std::max(worst_eroded, static_cast<double>(last.proj_free_rays_occ) / std::max(1, last.occ_rays));
  }
  const double n = static_cast<double>(frames.size());
  RecordProperty("frames", static_cast<int>(frames.size()));
  RecordProperty("projected_voxels_per_frame", std::to_string(projected / n));
  RecordProperty("end_voxels_per_frame", std::to_string(ends / n));
  RecordProperty("occupied_rays", last.occ_rays);
  RecordProperty("occupied_projective", last.occ_proj);
  RecordProperty("free_rays", last.free_rays);
  RecordProperty("free_projective", last.free_proj);
  RecordProperty("occupied_both", last.occ_both);
  RecordProperty("free_both", last.free_both);
  RecordProperty("occupied_both", last.occ_both);
  RecordProperty("free_both", last.free_both);
  RecordProperty("occupied_jaccard_end", std::to_string(last.OccupiedJaccard()));
  RecordProperty("free_jaccard_end", std::to_string(last.FreeJaccard()));
  RecordProperty("occupied_jaccard_worst", std::to_string(worst_occ_j));
  RecordProperty("free_jaccard_worst", std::to_string(worst_free_j));
  RecordProperty("projective_free_rays_occupied_worst", std::to_string(worst_eroded));

  // measured (180 frames of 6 s, sampled every 30 frames and at the end):
  // occupied voxels 6,491 (rays) and 7,314 (projective) at the end, every
  // rays-occupied voxel occupied in projective too; Jaccard 0.887 at the end,
  // 0.856 at the worst sample. Free voxels 63,623 and 56,611, every
  // projective-free voxel free in rays too; Jaccard 0.890 at the end, 0.837
  // at the worst sample. Projective frees less: in single frames the voxels
  // only the rays free have their centre outside the view or range (49%;
  // rays near the image border and the camera cross voxels whose centre is
  // outside), in a pixel block with a pixel without a ray (46%: no depth,
  // too close, a pedestrian's box) or within the half-diagonal margin of a
  // surface of the block (5%); none other. So it erodes less occupancy, and
  // no voxel occupied by rays is observed free in projective (measured 0).
  // ~23,300 voxels projected a frame against ~5,050 end voxels (rays)
  ASSERT_GT(last.occ_rays, 1000);
  ASSERT_GT(last.free_rays, 10000);
  EXPECT_GE(worst_occ_j, 0.80);
  EXPECT_GE(worst_free_j, 0.78);
  EXPECT_LE(worst_eroded, 0.002);
  // projective's free space lies inside the rays' (measured: wholly)
  EXPECT_GE(static_cast<double>(last.free_both), 0.99 * last.free_proj);
  EXPECT_GE(static_cast<double>(last.occ_both), 0.99 * last.occ_rays);
}

// the robot flies the street with projective free space (set like any key)
TEST(FreeSpace, TheStreetFliesWithProjectiveFreeSpace) {
  const auto sc = scenarios::LoadScenario("scenarios/street.yaml", {"map.free_space=projective"});
  ASSERT_EQ(sc.config.robot.map.free_space, core::FreeSpace::kProjective);
  scenarios::EpisodeOptions o;
  o.seed = 1;
  o.duration_s = kFlightS;
  std::size_t projected = 0;
  o.observer = [&](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
    projected = std::max(projected, loop.robot().map().LastProjectedVoxels());
  };
  const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
  EXPECT_EQ(m.status, "ok") << m.failure_reason;
  EXPECT_EQ(m.collisions + m.crashes, 0);
  EXPECT_GT(projected, 10000u);
}

}  // namespace
}  // namespace asaa
