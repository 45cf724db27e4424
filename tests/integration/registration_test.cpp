// Registration in the closed loop: on ideal stereo depth in a static world,
// with the camera sweeping at the gaze rate limit while the robot cruises,
// every occupied voxel of the map lies on true geometry and the true surfaces
// in view are held. What could break it is registration alone: pose and head
// angle at the capture time (time sync), and the camera extrinsics.

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include <gtest/gtest.h>

#include "core/units.hpp"
#include "core/pipeline.hpp"
#include "scenarios/episode.hpp"
#include "sim/meters/map_quality.hpp"
#include "sim/sensors/sensors.hpp"

namespace asaa {
namespace {

constexpr double kSweepYawW = 1.0;        // gaze swings between -1 and +1 rad of world yaw (rad)
constexpr double kSweepHalfPeriodS = 1.8;  // time per swing: 2 rad at 1.2 rad/s take 1.67 s (s)
constexpr double kSampleEveryS = 0.5;     // map-quality samples (s)
constexpr double kRecallRadiusM = 3.0;    // recall counts surface voxels this close (m)
constexpr int kMinSurfaceVoxels = 100;    // samples with fewer in view are not judged alone (-)

struct Flight {
  sim::RunMetrics m;
  int samples = 0;                 // samples with kMinSurfaceVoxels or more in view
  int occupied = 0, occupied_near_truth = 0;  // summed over the samples
  int surface_seen = 0, surface_occupied = 0;
  double max_sdf_m = 0.0;          // largest sdf of an occupied voxel centre (m)
  double min_recall = std::numeric_limits<double>::infinity();
  double mean_rate_rad_s = 0.0;    // mean |camera yaw rate in W| over the flight (rad/s)
  double peak_rate_rad_s = 0.0;    // largest |camera yaw rate in W| (rad/s)
};

Flight Fly(const std::string& paradigm, const std::string& free_space) {
  const auto sc = scenarios::LoadScenario("tests/data/registration/corridor.yaml", {"map.free_space=" + free_space});
  const double hfov = core::DegToRad(sc.config.sensors.camera.fov_deg);
  Flight f;
  int steps = 0;
  double rate_sum = 0.0;
  scenarios::EpisodeOptions o;
  o.paradigm = paradigm;
  o.seed = 1;
  o.observer = [&](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
    // the commanded sweep: a square wave of world yaw, realised at the rate limit
    const double t = loop.Time();
    const bool left = static_cast<long>(std::floor(t / kSweepHalfPeriodS)) % 2 == 0;
    const_cast<sim::ClosedLoop&>(loop).robot().SetGazeOverride(left ? kSweepYawW : -kSweepYawW);
    const sim::QuadState& quad = loop.world().Quad();
    ++steps;
    rate_sum += std::abs(quad.w_WH.z());
    f.peak_rate_rad_s = std::max(f.peak_rate_rad_s, std::abs(quad.w_WH.z()));

    // the map against the truth every sample period, past the first one
    const double dt = loop.schedule().dt_s;
    const long every = std::lround(kSampleEveryS / dt);
    if (loop.StepIndex() % every != 0 || loop.StepIndex() == 0) return;
    const Eigen::Isometry3d T_WC = sim::CameraPoseFromQuad(quad, loop.setup().vehicle);
    const auto in_view = [&](const Eigen::Vector3d& c_W) {
      const Eigen::Vector3d r_C = T_WC.inverse() * c_W;
      return r_C.x() > 0.0 && std::abs(std::atan2(r_C.y(), r_C.x())) <= 0.5 * hfov;
    };
    const sim::MapQualitySample q =
        sim::MeasureMapQuality(loop.robot().map(), loop.setup().world, quad.p_WB, kRecallRadiusM, in_view);
    f.occupied += q.occupied;
    f.occupied_near_truth += q.occupied_near_truth;
    f.max_sdf_m = std::max(f.max_sdf_m, q.max_occupied_sdf_m);
    f.surface_seen += q.surface_seen;
    f.surface_occupied += q.surface_occupied;
    if (q.surface_seen < kMinSurfaceVoxels) return;  // a few voxels at the edge of an object
    ++f.samples;
    f.min_recall = std::min(f.min_recall, q.Recall());
  };
  f.m = scenarios::RunEpisode(sc, o);
  f.mean_rate_rad_s = steps > 0 ? rate_sum / steps : 0.0;
  return f;
}

class Registration : public ::testing::TestWithParam<std::tuple<std::string, std::string>> {};

TEST_P(Registration, MapHoldsOnlyTrueGeometryWhileTheCameraSweeps) {
  const auto& [paradigm, free_space] = GetParam();
  const Flight f = Fly(paradigm, free_space);
  RecordProperty("samples", f.samples);
  RecordProperty("occupied_voxel_samples", f.occupied);
  RecordProperty("max_occupied_sdf_m", std::to_string(f.max_sdf_m));
  RecordProperty("recall", std::to_string(static_cast<double>(f.surface_occupied) / f.surface_seen));
  RecordProperty("min_recall", std::to_string(f.min_recall));
  RecordProperty("mean_rate_rad_s", std::to_string(f.mean_rate_rad_s));
  RecordProperty("peak_rate_rad_s", std::to_string(f.peak_rate_rad_s));
  RecordProperty("mean_speed_mps", std::to_string(f.m.mean_speed_mps));

  // the flight it should be: the whole corridor, nothing hit, the camera
  // turning at the rate limit (the servo holds 1.2 rad/s, mean 1.03; the body
  // yaw lags and overshoots to 2 rad/s, mean 0.77). Unseen space is not
  // planned into, so with the gaze swinging off the path the robot slows down
  // (measured 0.81-0.83 m/s against 1.18 with unseen space free)
  EXPECT_EQ(f.m.status, "ok") << f.m.failure_reason;
  EXPECT_EQ(f.m.goals_reached, 1);
  EXPECT_EQ(f.m.collisions + f.m.crashes, 0);
  EXPECT_GT(f.m.mean_speed_mps, 0.6);
  EXPECT_GT(f.mean_rate_rad_s, 0.6);
  EXPECT_GT(f.peak_rate_rad_s, 1.1);
  ASSERT_GE(f.samples, 8);

  // precision: every occupied voxel centre within one voxel edge of the truth
  // (a hit voxel's centre is at most sqrt(3)/2 res = 0.104 m from the surface
  // point that made it; measured at most 0.092 m, so the 0.11 m bound below
  // leaves 6 mm for registration error at the worst-placed voxel)
  EXPECT_EQ(f.occupied_near_truth, f.occupied) << "largest sdf " << f.max_sdf_m << " m";
  EXPECT_LE(f.max_sdf_m, 0.11);
  // recall of the true surfaces in view within 3 m: most are held, summed
  // over the samples (measured 0.83-0.84; 0.91 with unseen space free, which
  // flies a straighter, faster line) and per sample (measured at least 0.48):
  // what is lost is carved by rays grazing surfaces and silhouettes, not
  // misplaced (precision above)
  EXPECT_GE(static_cast<double>(f.surface_occupied) / f.surface_seen, 0.75);
  EXPECT_GE(f.min_recall, 0.4);
}

// each paradigm with each free-space rule (map.free_space)
INSTANTIATE_TEST_SUITE_P(Paradigms, Registration,
                         ::testing::Combine(::testing::ValuesIn(core::ParadigmNames()),
                                            ::testing::Values(std::string("rays"), std::string("projective"))),
                         [](const ::testing::TestParamInfo<std::tuple<std::string, std::string>>& p) {
                           return std::get<0>(p.param) + "_" + std::get<1>(p.param);
                         });

}  // namespace
}  // namespace asaa
