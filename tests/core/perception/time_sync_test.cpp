#include "core/perception/time_sync.hpp"

#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "core/units.hpp"

namespace asaa::core {
namespace {

// a known trajectory: linear position, constant yaw rate, linear head angle
Eigen::Vector3d P(double t) { return {1.0 + 0.8 * t, -2.0 + 0.3 * t, 1.5 - 0.1 * t}; }
double Yaw(double t) { return 0.2 + 0.7 * t; }
double Head(double t) { return -1.0 + 1.1 * t; }

TimeSync Filled(const TimeSyncParams& p, double t_end, double image_delay_s = 0.0) {
  TimeSync ts(p, image_delay_s);
  for (int k = 0; k * 0.01 <= t_end + 1e-12; ++k) {
    PoseStamped s;
    s.stamp_s = k * 0.01;  // 100 Hz
    s.p_WB = P(s.stamp_s);
    s.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(Yaw(s.stamp_s), Eigen::Vector3d::UnitZ()));
    s.v_WB = Eigen::Vector3d(0.8, 0.3, -0.1);
    ts.AddPose(s);
  }
  for (int k = 0; k * 0.02 <= t_end + 1e-12; ++k) {
    HeadAngleStamped h;
    h.stamp_s = k * 0.02;  // 50 Hz
    h.angle_rad = Head(h.stamp_s);
    ts.AddHeadAngle(h);
  }
  return ts;
}

TEST(TimeSync, InterpolationRecoversLinearMotionExactly) {
  TimeSyncParams p;
  const TimeSync ts = Filled(p, 2.0, 0.035);
  for (double T = 1.2; T < 2.0; T += 0.0333) {
    const SyncedState s = ts.Query(T);
    ASSERT_EQ(s.status, SyncStatus::kOk) << ToString(s.status);
    const double tc = T - 0.035;
    EXPECT_NEAR(s.t_corrected_s, tc, 1e-15);
    EXPECT_LT((s.pose.p_WB - P(tc)).norm(), 1e-9);
    const Eigen::Matrix3d R = s.pose.q_WB.toRotationMatrix();
    EXPECT_LT(std::abs(AngleDiff(std::atan2(R(1, 0), R(0, 0)), Yaw(tc))), 1e-9);
    EXPECT_NEAR(s.pose.q_WB.norm(), 1.0, 1e-12);
    EXPECT_NEAR(s.head_angle_rad, Head(tc), 1e-9);
    EXPECT_NEAR(s.pose.stamp_s, tc, 1e-15);
  }
}

TEST(TimeSync, NearestPicksTheCloserSample) {
  TimeSyncParams p;
  p.interpolate = false;
  const TimeSync ts = Filled(p, 1.0);
  const SyncedState a = ts.QueryCorrected(0.503);  // poses 0.50 / 0.51, heads 0.50 / 0.52
  ASSERT_EQ(a.status, SyncStatus::kOk);
  EXPECT_LT((a.pose.p_WB - P(0.50)).norm(), 1e-12);
  EXPECT_NEAR(a.head_angle_rad, Head(0.50), 1e-12);
  const SyncedState b = ts.QueryCorrected(0.5075);
  EXPECT_LT((b.pose.p_WB - P(0.51)).norm(), 1e-12);
  EXPECT_NEAR(b.head_angle_rad, Head(0.50), 1e-12);
  const SyncedState c = ts.QueryCorrected(0.5150);
  EXPECT_NEAR(c.head_angle_rad, Head(0.52), 1e-12);
}

TEST(TimeSync, StatusWhenDataIsMissing) {
  TimeSyncParams p;
  TimeSync ts(p);
  EXPECT_EQ(ts.QueryCorrected(0.0).status, SyncStatus::kEmpty);
  PoseStamped s;
  s.stamp_s = 1.0;
  ts.AddPose(s);
  EXPECT_EQ(ts.QueryCorrected(1.0).status, SyncStatus::kEmpty);  // no head angle yet
  HeadAngleStamped h;
  h.stamp_s = 1.0;
  ts.AddHeadAngle(h);
  EXPECT_EQ(ts.QueryCorrected(1.0).status, SyncStatus::kOk);
  EXPECT_EQ(ts.QueryCorrected(1.001).status, SyncStatus::kNotYetArrived);
  EXPECT_EQ(ts.QueryCorrected(0.999).status, SyncStatus::kTooOld);
  // newer than the newest head angle although poses have it
  s.stamp_s = 1.1;
  ts.AddPose(s);
  EXPECT_EQ(ts.QueryCorrected(1.05).status, SyncStatus::kNotYetArrived);
  EXPECT_EQ(std::string(ToString(SyncStatus::kTooOld)), "too_old");
  EXPECT_EQ(std::string(ToString(SyncStatus::kNotYetArrived)), "not_yet_arrived");
}

TEST(TimeSync, MemoryIsBoundedAndOldQueriesWorkInTheWindow) {
  TimeSyncParams p;
  p.window_s = 1.0;
  const TimeSync ts = Filled(p, 20.0);
  EXPECT_LE(ts.NumPoses(), 102u);
  EXPECT_LE(ts.NumHeadAngles(), 52u);
  // a detection 180 ms late still finds its pose, repeatedly (queries do not pop)
  for (int k = 0; k < 3; ++k) {
    const SyncedState s = ts.QueryCorrected(20.0 - 0.18);
    ASSERT_EQ(s.status, SyncStatus::kOk);
    EXPECT_LT((s.pose.p_WB - P(20.0 - 0.18)).norm(), 1e-9);
  }
  EXPECT_EQ(ts.QueryCorrected(20.0 - 1.5).status, SyncStatus::kTooOld);
  TimeSyncParams q;
  q.max_samples = 10;
  const TimeSync small = Filled(q, 2.0);
  EXPECT_EQ(small.NumPoses(), 10u);
  EXPECT_EQ(small.NumHeadAngles(), 10u);
}

TEST(TimeSync, OutOfOrderSamplesAreSorted) {
  TimeSync ts(TimeSyncParams{});
  for (double t : {0.0, 0.2, 0.1}) {
    PoseStamped s;
    s.stamp_s = t;
    s.p_WB = P(t);
    ts.AddPose(s);
    HeadAngleStamped h;
    h.stamp_s = t;
    h.angle_rad = Head(t);
    ts.AddHeadAngle(h);
  }
  const SyncedState s = ts.QueryCorrected(0.15);
  ASSERT_EQ(s.status, SyncStatus::kOk);
  EXPECT_LT((s.pose.p_WB - P(0.15)).norm(), 1e-9);
  EXPECT_NEAR(s.head_angle_rad, Head(0.15), 1e-9);
}

}  // namespace
}  // namespace asaa::core
