#include "core/units.hpp"
#include "sim/sensors/sensors.hpp"

#include <cmath>
#include <map>

#include <gtest/gtest.h>

#include "tests/sim/sim_test_util.hpp"

namespace asaa::sim {
namespace {

using testing::kPi;

const Schedule kSchedule{LoopRates{}};  // 1 kHz physics, the default rates

SensorParams SmallParams() {
  SensorParams p;
  p.camera.width = 80;
  p.camera.height = 60;
  return p;
}

std::vector<PedestrianState> Crowd() {
  std::vector<PedestrianState> peds(2);
  peds[0].id = 3;
  peds[0].p_W = {3.0, 0.3};
  peds[1].id = 5;
  peds[1].p_W = {6.0, -1.0};
  return peds;
}

struct SimRun {
  SensorOutbox all;
  std::vector<double> captures;
};

// 2 s of a 1 kHz loop with a head sweeping back and forth
SimRun Simulate(const SensorParams& sp, std::uint64_t seed, double T = 2.0) {
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  Sensors s(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, seed);
  SimRun run;
  SensorOutbox out;
  auto peds = Crowd();
  for (int k = 0; k <= static_cast<int>(std::lround(T * 1000)); ++k) {
    const double t = k * 1e-3;
    QuadState q = testing::QuadAt({0, 0, 1.2}, 0.0, 0.8 * std::sin(2.0 * t), vp);
    q.w_WH = {0, 0, 1.6 * std::cos(2.0 * t)};
    for (auto& p : peds) {
      p.v_W = {0.0, 1.0};
      p.p_W.y() += 1e-3;
      p.gait_phase += 0.01;
    }
    const double before = s.LastCaptureTime();
    out.Clear();
    s.Step(k, t, q, peds, &out);
    if (s.LastCaptureTime() != before) run.captures.push_back(s.LastCaptureTime());
    for (auto& m : out.depth_images) {
      EXPECT_NEAR(m.stamp_s, t, 1e-9);  // available exactly at its stamp
      run.all.depth_images.push_back(m);
    }
    for (auto& m : out.detections) {
      EXPECT_NEAR(m.arrival_s, t, 1e-9);
      run.all.detections.push_back(m);
    }
    for (auto& m : out.poses) run.all.poses.push_back(m);
    for (auto& m : out.autopilot) run.all.autopilot.push_back(m);
    for (auto& m : out.head_angles) run.all.head_angles.push_back(m);
  }
  return run;
}

TEST(Sensors, ImageStampMinusCaptureIsTheConfiguredDelay) {
  const SensorParams sp = SmallParams();
  const SimRun run = Simulate(sp, 1);
  ASSERT_GE(run.captures.size(), 60u);  // 30 Hz over 2 s
  ASSERT_LE(run.captures.size(), 61u);
  // every capture but the last few (still in flight) is delivered, in order
  ASSERT_GE(run.all.depth_images.size(), run.captures.size() - 1);
  for (size_t i = 0; i < run.all.depth_images.size(); ++i) {
    EXPECT_NEAR(run.all.depth_images[i].stamp_s - run.captures[i], kSchedule.image_delay_s, 1e-12);
    EXPECT_EQ(run.all.depth_images[i].K.width, 80);
    EXPECT_EQ(run.all.depth_images[i].depth_m.size(), 80u * 60u);
  }
  for (size_t i = 1; i < run.captures.size(); ++i)
    EXPECT_NEAR(run.captures[i] - run.captures[i - 1], 1.0 / 30.0, 1e-3 + 1e-9);
}

TEST(Sensors, DetectionLatencyIsExactlyTheConfiguredOne) {
  const SensorParams sp = SmallParams();
  const SimRun run = Simulate(sp, 2);
  // 15 Hz detector on a 30 Hz camera: every other capture
  ASSERT_GE(run.all.detections.size(), 26u);
  ASSERT_LE(run.all.detections.size(), 28u);
  for (const auto& d : run.all.detections) {
    const double capture = d.image_stamp_s - kSchedule.image_delay_s;
    EXPECT_NEAR(d.arrival_s - capture, kSchedule.detector_latency_s, 1e-12);
  }
  int with_boxes = 0;
  for (const auto& d : run.all.detections) with_boxes += d.boxes.empty() ? 0 : 1;
  EXPECT_GT(with_boxes, 0);
}

TEST(Sensors, PoseAndEncoderRatesAndQuantisation) {
  const SensorParams sp = SmallParams();
  const SimRun run = Simulate(sp, 3);
  EXPECT_EQ(run.all.poses.size(), 201u);       // 100 Hz, t = 0 .. 2 s inclusive
  EXPECT_EQ(run.all.autopilot.size(), 1001u);  // 500 Hz
  EXPECT_EQ(run.all.head_angles.size(), 101u);  // 50 Hz
  const double res = core::DegToRad(sp.encoder.resolution_deg);
  for (const auto& a : run.all.head_angles) {
    const double steps = a.angle_rad / res;
    EXPECT_NEAR(steps, std::round(steps), 1e-9);
    EXPECT_NEAR(a.angle_rad, 0.8 * std::sin(2.0 * a.stamp_s), 0.5 * res + 1e-12);
  }
  for (size_t i = 1; i < run.all.poses.size(); ++i)
    EXPECT_NEAR(run.all.poses[i].stamp_s - run.all.poses[i - 1].stamp_s, 0.01, 1e-9);
}

TEST(Sensors, DeterministicGivenTheSeed) {
  SensorParams sp = SmallParams();
  sp.pose.position_sigma_m = 0.01;
  const SimRun a = Simulate(sp, 9, 0.5), b = Simulate(sp, 9, 0.5), c = Simulate(sp, 10, 0.5);
  ASSERT_EQ(a.all.depth_images.size(), b.all.depth_images.size());
  for (size_t i = 0; i < a.all.depth_images.size(); ++i)
    EXPECT_EQ(a.all.depth_images[i].depth_m, b.all.depth_images[i].depth_m);
  ASSERT_EQ(a.all.poses.size(), b.all.poses.size());
  for (size_t i = 0; i < a.all.poses.size(); ++i) EXPECT_EQ(a.all.poses[i].p_WB, b.all.poses[i].p_WB);
  EXPECT_NE(a.all.depth_images[3].depth_m, c.all.depth_images[3].depth_m);
}

TEST(Sensors, RecyclingTheOutboxChangesNoMessage) {
  // a loop that hands the depth buffers back (ClosedLoop does) and one that
  // does not get the same messages
  const SensorParams sp = SmallParams();
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  Sensors a(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, 4), b(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, 4);
  SensorOutbox out_a, out_b;
  const auto peds = Crowd();
  int images = 0;
  for (int k = 0; k <= 400; ++k) {
    const double t = k * 1e-3;
    QuadState q = testing::QuadAt({0, 0, 1.2}, 0.0, 0.5 * std::sin(3.0 * t), vp);
    q.w_WH = {0, 0, 1.5 * std::cos(3.0 * t)};
    a.Recycle(&out_a);
    out_b.Clear();
    a.Step(k, t, q, peds, &out_a);
    b.Step(k, t, q, peds, &out_b);
    ASSERT_EQ(out_a.depth_images.size(), out_b.depth_images.size());
    for (size_t i = 0; i < out_a.depth_images.size(); ++i) {
      EXPECT_EQ(out_a.depth_images[i].depth_m, out_b.depth_images[i].depth_m);
      ++images;
    }
    ASSERT_EQ(out_a.detections.size(), out_b.detections.size());
    EXPECT_TRUE(out_a.poses.empty() || out_a.poses[0].p_WB == out_b.poses[0].p_WB);
  }
  EXPECT_GT(images, 10);
}

TEST(Sensors, RangeCullingChangesNoImageNorBox) {
  // camera.range_cull on and off: the same depth images and detections bit
  // for bit (false positives frequent), while the truth frames differ beyond
  // the cull depth (every image on the machine this was written on; 1 in 20
  // allowed for llvmpipe's rare edge pixel, see DepthIdFrame)
  SensorParams on = SmallParams();
  on.camera.width = 160;
  on.camera.height = 120;
  on.detector.false_positive_rate = 0.3;
  SensorParams off = on;
  off.camera.range_cull = false;
  const WorldConfig world = testing::DeepWorld();
  const core::VehicleParams vp;
  Sensors a(on, core::DegToRad(on.camera.fov_deg), world, vp, kSchedule, 5), b(off, core::DegToRad(off.camera.fov_deg), world, vp, kSchedule, 5);
  SensorOutbox out_a, out_b;
  int images = 0, boxes = 0, truth_differs = 0, images_differ = 0, detections = 0, detections_differ = 0;
  for (int k = 0; k <= 2000; ++k) {
    const double t = k * 1e-3;
    QuadState q = testing::QuadAt({0.5 * t, 0, 1.2}, 0.0, 0.6 * std::sin(2.0 * t), vp);
    q.w_WH = {0, 0, 1.2 * std::cos(2.0 * t)};
    const auto peds = testing::DeepCrowd(t);
    const double before = a.LastCaptureTime();
    out_a.Clear();
    out_b.Clear();
    a.Step(k, t, q, peds, &out_a);
    b.Step(k, t, q, peds, &out_b);
    if (a.LastCaptureTime() != before) {
      EXPECT_TRUE(std::isfinite(a.LastFrame().cull_depth_m));
      truth_differs += a.LastFrame().depth_m != b.LastFrame().depth_m;
    }
    ASSERT_EQ(out_a.depth_images.size(), out_b.depth_images.size());
    for (size_t i = 0; i < out_a.depth_images.size(); ++i, ++images)
      images_differ += out_a.depth_images[i].depth_m != out_b.depth_images[i].depth_m;
    ASSERT_EQ(out_a.detections.size(), out_b.detections.size());
    for (size_t i = 0; i < out_a.detections.size(); ++i, ++detections) {
      detections_differ += !testing::SameBoxes(out_a.detections[i].boxes, out_b.detections[i].boxes);
      boxes += static_cast<int>(out_a.detections[i].boxes.size());
    }
  }
  EXPECT_GT(images, 50);
  EXPECT_LE(images_differ, images / 20);
  EXPECT_LE(detections_differ, detections / 20);
  EXPECT_GT(boxes, 50);
  EXPECT_GT(truth_differs, 10);
}

TEST(Sensors, IdealModeReturnsTruthWithinRange) {
  SensorParams sp = SmallParams();
  sp.stereo.mode = StereoMode::kIdeal;
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  Sensors s(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, 1);
  SensorOutbox out;
  const QuadState q = testing::QuadAt({0, 0, 1.2}, 0.4, 0.3, vp);
  s.Step(0, 0.0, q, {}, &out);
  s.Step(std::lround(kSchedule.image_delay_s * 1000.0), kSchedule.image_delay_s, q, {}, &out);
  ASSERT_EQ(out.depth_images.size(), 1u);
  const auto& truth = s.LastFrame().depth_m;
  const auto& d = out.depth_images[0].depth_m;
  for (size_t i = 0; i < d.size(); ++i) {
    if (truth[i] >= sp.stereo.min_depth_m && truth[i] <= sp.stereo.max_depth_m)
      EXPECT_EQ(d[i], truth[i]);
    else
      EXPECT_EQ(d[i], 0.0f);
  }
  // the camera pose follows the head: T_WC = T_WH * translation(p_HC)
  const Eigen::Isometry3d T_WC = CameraPoseFromQuad(q, vp);
  EXPECT_TRUE(T_WC.translation().isApprox(q.p_WH + q.q_WH * vp.p_HC, 1e-12));
}

TEST(Sensors, ImagesCarryTheDriversIntrinsicsTheTruthRendersWithItsOwn) {
  SensorParams sp = SmallParams();
  sp.stereo.mode = StereoMode::kIdeal;
  const QuadState q = testing::QuadAt({0, 0, 1.2}, 0.0, 0.0, core::VehicleParams{});
  for (const double info_deg : {80.0, 70.0}) {
    Sensors s(sp, core::DegToRad(info_deg), testing::TestWorld(), core::VehicleParams{}, kSchedule, 1);
    SensorOutbox out;
    s.Step(0, 0.0, q, {}, &out);
    s.Step(std::lround(kSchedule.image_delay_s * 1000.0), kSchedule.image_delay_s, q, {}, &out);
    ASSERT_EQ(out.depth_images.size(), 1u);
    const auto K_info = core::CameraIntrinsics::FromFov(80, 60, core::DegToRad(info_deg));
    EXPECT_EQ(out.depth_images[0].K.fx, K_info.fx);
    EXPECT_EQ(s.Intrinsics().fx, core::CameraIntrinsics::FromFov(80, 60, core::DegToRad(80.0)).fx);
  }
}

}  // namespace
}  // namespace asaa::sim

namespace asaa::sim {
namespace {

TEST(Sensors, SgbmModeDeliversMatchedDepth) {
  SensorParams sp;
  sp.stereo.mode = StereoMode::kSgbm;  // 320 x 240
  WorldConfig world = testing::TestWorld();
  ObjectConfig wall;
  wall.type = ObjectType::kBox;
  wall.position = {3.1, 0.0, 2.0};
  wall.size = {0.2, 10.0, 4.0};
  wall.texture = 2;
  world.objects.push_back(wall);
  const core::VehicleParams vp;
  Sensors s(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, 1);
  SensorOutbox out;
  const QuadState q = testing::QuadAt({0, 0, 1.5}, 0.0, 0.0, vp);
  s.Step(0, 0.0, q, {}, &out);
  s.Step(std::lround(kSchedule.image_delay_s * 1000.0), kSchedule.image_delay_s, q, {}, &out);
  ASSERT_EQ(out.depth_images.size(), 1u);
  const auto& d = out.depth_images[0].depth_m;
  const auto& truth = s.LastFrame().depth_m;
  int valid = 0, good = 0;
  for (size_t i = 0; i < d.size(); ++i) {
    if (!(d[i] > 0) || truth[i] > 5.0f) continue;  // matching quality, where disparity is >= 4 px
    ++valid;
    if (std::abs(d[i] - truth[i]) < 0.05 * truth[i]) ++good;
  }
  EXPECT_GT(valid, static_cast<int>(d.size() / 3));
  EXPECT_GT(good, valid * 8 / 10);
}

}  // namespace
}  // namespace asaa::sim

namespace asaa::sim {
namespace {

TEST(Sensors, ThePoseStreamsDelayAndNoiseAreTheConfiguredOnes) {
  SensorParams sp = SmallParams();
  sp.pose.delay_s = 0.05;
  sp.pose.velocity_sigma_mps = 0.1;
  sp.pose.attitude_sigma_rad = 0.02;
  const WorldConfig world = testing::TestWorld();
  const core::VehicleParams vp;
  Sensors s(sp, core::DegToRad(sp.camera.fov_deg), world, vp, kSchedule, 4);
  SensorOutbox out;
  double sum2_v = 0.0, sum2_tilt = 0.0;
  int n = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 1e-3;
    QuadState q = testing::QuadAt({t, 0, 1.2}, 0.0, 0.0, vp);  // flying along x at 1 m/s
    q.v_WB = {1.0, 0.0, 0.0};
    out.Clear();
    s.Step(k, t, q, {}, &out);
    for (const core::PoseStamped& m : out.poses) {
      if (t < sp.pose.delay_s) continue;
      EXPECT_NEAR(m.stamp_s, t - sp.pose.delay_s, 1e-9);  // the state of delay_s ago, stamped then
      EXPECT_NEAR(m.p_WB.x(), m.stamp_s, 1e-9);           // no position noise configured
      sum2_v += (m.v_WB - Eigen::Vector3d(1.0, 0.0, 0.0)).squaredNorm() / 3.0;
      const Eigen::Vector3d z = m.q_WB * Eigen::Vector3d::UnitZ();
      sum2_tilt += std::pow(std::acos(std::min(1.0, z.z())), 2) / 2.0;
      ++n;
    }
    for (const core::PoseStamped& m : out.autopilot) EXPECT_NEAR(m.stamp_s, t, 1e-12);  // not delayed
  }
  ASSERT_GT(n, 250);
  EXPECT_NEAR(std::sqrt(sum2_v / n), sp.pose.velocity_sigma_mps, 0.015);
  EXPECT_NEAR(std::sqrt(sum2_tilt / n), sp.pose.attitude_sigma_rad, 0.004);
}

}  // namespace
}  // namespace asaa::sim
