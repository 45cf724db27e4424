// The pipeline's wiring, without the simulator: pose, encoder, depth and
// detection streams in (a ray-cast wall and a standing person, a kinematic
// robot that flies its setpoints exactly and a hinge that turns at the
// commanded rate), the gaze target, the setpoint and the head command out.
#include "core/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <functional>
#include <string>

#include <gtest/gtest.h>

#include "core/units.hpp"

namespace asaa::core {
namespace {

constexpr double kWallX = 4.0;                      // a wall across the view (m)
const Eigen::Vector2d kPerson(3.2, -0.9);           // a person standing there (m)
constexpr double kPersonR = 0.25, kPersonH = 1.7;   // (m)
constexpr double kImageDelay = 0.03;                // the default calibration's T_delay (s)

// depth along the optical axis of pixel (u, v) for a camera at T_WC; 0: none
float CastDepth(const CameraIntrinsics& K, const Eigen::Isometry3d& T_WC, double u, double v) {
  const Eigen::Vector3d d_W = T_WC.linear() * K.BackProject(u, v, 1.0);  // x_C = 1: t is the depth
  const Eigen::Vector3d o = T_WC.translation();
  double best = 1e9;
  if (d_W.x() > 1e-9) best = (kWallX - o.x()) / d_W.x();
  // the person's vertical cylinder
  const Eigen::Vector2d oc = o.head<2>() - kPerson, dh = d_W.head<2>();
  const double a = dh.squaredNorm(), b = 2.0 * oc.dot(dh), c = oc.squaredNorm() - kPersonR * kPersonR;
  const double disc = b * b - 4.0 * a * c;
  if (a > 1e-12 && disc >= 0.0) {
    const double t = (-b - std::sqrt(disc)) / (2.0 * a);
    const double z = o.z() + t * d_W.z();
    if (t > 0.0 && z >= 0.0 && z <= kPersonH) best = std::min(best, t);
  }
  return best < 10.0 ? static_cast<float>(best) : 0.0f;
}

// a kinematic robot and its sensor streams around one Pipeline
class Rig {
 public:
  explicit Rig(const std::string& paradigm, double yaw0 = 0.3) : yaw_(yaw0) {
    PipelineParams p;
    p.paradigm = paradigm;
    robot_ = std::make_unique<Pipeline>(p, vehicle_);
    K_ = CameraIntrinsics::FromFov(160, 120, DegToRad(80.0));
  }
  Pipeline& robot() { return *robot_; }
  double hinge() const { return hinge_; }
  double yaw() const { return yaw_; }
  const Eigen::Vector3d& p_W() const { return p_W_; }

  // runs to t_end at 1 ms ticks; `each_control` after every control step
  void RunTo(double t_end, const std::function<void(double t, double prev_yaw, const HeadCommand&)>& each_control = {}) {
    for (; k_ * 1e-3 < t_end - 1e-9; ++k_) {
      const double t = k_ * 1e-3;
      if (k_ % 10 == 0) {
        PoseStamped pose;
        pose.stamp_s = t;
        pose.p_WB = p_W_;
        pose.v_WB = v_W_;
        pose.q_WB = Eigen::Quaterniond(Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()));
        robot_->OnPose(pose);
        robot_->OnAutopilotState(pose);
      }
      if (k_ % 20 == 0) robot_->OnHeadAngle({t, hinge_});
      if (k_ % 33 == 0) Capture(t);
      while (!depth_.empty() && depth_.front().stamp_s <= t + 1e-9) {
        robot_->OnDepth(depth_.front());
        depth_.pop_front();
      }
      while (!detections_.empty() && detections_.front().arrival_s <= t + 1e-9) {
        robot_->OnDetections(detections_.front());
        detections_.pop_front();
      }
      if (k_ % 100 == 0) robot_->StepPlanner(t);
      if (k_ % 20 == 0) {
        head_ = robot_->StepServo(t, 0.02);
        hinge_ += head_.rate_rad_s * 0.02;  // a servo without lag
      }
      if (k_ % 10 == 0) {
        const double prev_yaw = yaw_;
        (void)robot_->StepControl(t, 0.01);
        const FlightSetpoint& sp = robot_->debug().setpoint;  // flown exactly
        p_W_ = sp.p_W;
        v_W_ = sp.v_W;
        yaw_ = sp.yaw_rad;
        if (each_control) each_control(t, prev_yaw, head_);
      }
    }
  }

 private:
  Eigen::Isometry3d CameraPose() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.translation() = p_W_;
    T.linear() = Eigen::AngleAxisd(yaw_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T_BH = Eigen::Isometry3d::Identity();
    T_BH.translation() = vehicle_.p_BH;
    T_BH.linear() = Eigen::AngleAxisd(hinge_, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    Eigen::Isometry3d T_HC = Eigen::Isometry3d::Identity();
    T_HC.translation() = vehicle_.p_HC;
    return T * T_BH * T_HC;
  }

  // a depth image captured now, delivered kImageDelay later; every other one detected
  void Capture(double t) {
    const Eigen::Isometry3d T_WC = CameraPose();
    DepthImage img;
    img.K = K_;
    img.stamp_s = t + kImageDelay;
    img.depth_m.resize(static_cast<std::size_t>(K_.width * K_.height));
    for (int v = 0; v < K_.height; ++v)
      for (int u = 0; u < K_.width; ++u)
        img.depth_m[static_cast<std::size_t>(v * K_.width + u)] = CastDepth(K_, T_WC, u + 0.5, v + 0.5);
    depth_.push_back(img);
    if (++frames_ % 2 != 0) return;
    // the person's box: its cylinder's silhouette corners projected
    const Eigen::Isometry3d T_CW = T_WC.inverse();
    Eigen::Vector2d lo(1e9, 1e9), hi(-1e9, -1e9);
    bool seen = true;
    const Eigen::Vector3d to_cam = (T_WC.translation() - Eigen::Vector3d(kPerson.x(), kPerson.y(), 0)).normalized();
    const Eigen::Vector3d side = Eigen::Vector3d(-to_cam.y(), to_cam.x(), 0).normalized() * kPersonR;
    for (double s : {-1.0, 1.0})
      for (double z : {0.0, kPersonH}) {
        Eigen::Vector2d uv;
        const Eigen::Vector3d p_W(kPerson.x() + s * side.x(), kPerson.y() + s * side.y(), z);
        if (!K_.Project(T_CW * p_W, &uv)) seen = false;
        lo = lo.cwiseMin(uv);
        hi = hi.cwiseMax(uv);
      }
    if (!seen || hi.x() < 0 || lo.x() > K_.width) return;
    Detections d;
    d.image_stamp_s = img.stamp_s;
    d.arrival_s = img.stamp_s + 0.15;
    BoundingBox b;
    b.u_min = std::max(0.0, lo.x());
    b.u_max = std::min<double>(K_.width, hi.x());
    b.v_min = std::max(0.0, lo.y());
    b.v_max = std::min<double>(K_.height, hi.y());
    d.boxes.push_back(b);
    detections_.push_back(d);
  }

  VehicleParams vehicle_;
  std::unique_ptr<Pipeline> robot_;
  CameraIntrinsics K_;
  long k_ = 0;
  int frames_ = 0;
  Eigen::Vector3d p_W_{0.0, 0.0, 1.5}, v_W_ = Eigen::Vector3d::Zero();
  double yaw_ = 0.0, hinge_ = 0.0;
  HeadCommand head_;
  std::deque<DepthImage> depth_;
  std::deque<Detections> detections_;
};

TEST(Pipeline, EachParadigmIsAGazePlannerTimesAnActuator) {
  const struct {
    const char* name;
    const char* planner;
    ActuatorKind actuator;
  } expected[] = {{"asaa", "multi_objective", ActuatorKind::kServo},
                  {"rotating_velocity", "velocity", ActuatorKind::kServo},
                  {"yaw_planned", "multi_objective", ActuatorKind::kBodyYaw},
                  {"yaw_velocity", "velocity", ActuatorKind::kBodyYaw}};
  ASSERT_EQ(ParadigmNames().size(), 4u);
  for (const auto& e : expected) {
    const ParadigmParts parts = PartsOf(ParseParadigm(e.name));
    EXPECT_STREQ(parts.gaze_planner, e.planner) << e.name;
    EXPECT_EQ(parts.actuator, e.actuator) << e.name;
    PipelineParams p;
    p.paradigm = e.name;
    p.gaze_rate_max_rad_s = 0.7;
    const Pipeline robot(p, VehicleParams{});
    EXPECT_EQ(robot.actuator().Kind(), e.actuator) << e.name;
    EXPECT_EQ(robot.actuator().HeadLocked(), e.actuator == ActuatorKind::kBodyYaw) << e.name;
    EXPECT_EQ(robot.actuator().RateMax(), 0.7) << e.name;  // the one gaze rate limit
  }
}

// depth, detections and poses in: a map, a confirmed track and a path out,
// with the person boxed out of the map
TEST(Pipeline, StreamsInGiveAMapATrackAndAPathOut) {
  for (const std::string& paradigm : ParadigmNames()) {
    Rig rig(paradigm, 0.0);
    rig.robot().SetGoal(Eigen::Vector3d(2.0, 0.8, 1.5));
    ModuleTimer timer;
    rig.robot().SetTimer(&timer);
    timer.Start();
    rig.RunTo(2.0);
    const ModuleCpu split = timer.Stop();
    const PipelineDebug& d = rig.robot().debug();
    EXPECT_GE(d.depth_frames, 55) << paradigm;  // 30 Hz for 2 s, less the delay
    // one map call a frame: the distance field, brought up to date when the
    // planner reads it, is timed as the map's but counted with its frames
    EXPECT_EQ(split.calls[static_cast<std::size_t>(Module::kMap)], d.depth_frames) << paradigm;
    EXPECT_GE(split.calls[static_cast<std::size_t>(Module::kPlanner)], 19) << paradigm;  // the rig plans at 10 Hz
    EXPECT_EQ(d.sync_failures, 0) << paradigm;
    EXPECT_GE(d.detections_frames, 15) << paradigm;  // 15 Hz while the person is in view
    // the wall is in the map, two hits or more
    const double res = rig.robot().map().Params().resolution_m;
    EXPECT_TRUE(rig.robot().map().IsOccupied({kWallX + 0.5 * res, 0.3, 1.5})) << paradigm;
    // one confirmed track at the person
    const std::vector<ObstaclePrediction> tracks = rig.robot().tracker().Predictions(2.0);
    ASSERT_EQ(tracks.size(), 1u) << paradigm;
    EXPECT_LT((tracks[0].p_W.head<2>() - kPerson).norm(), 0.3) << paradigm;
    // the person is not in the map: its box was cleared
    for (double dx : {-0.15, 0.0, 0.15})
      EXPECT_FALSE(rig.robot().map().IsOccupied({kPerson.x() + dx, kPerson.y(), 1.0})) << paradigm;
    // and the robot flew toward its goal
    EXPECT_TRUE(d.has_path) << paradigm;
    EXPECT_LT((rig.p_W() - Eigen::Vector3d(2.0, 0.8, 1.5)).norm(), 2.0) << paradigm;
  }
}

// a reader outside the robot (a meter) that reads the map before the planner
// does brings the distance field up to date as the map's work: the map's
// time stays whole, counted with its frames, whoever reads first
TEST(Pipeline, AReadOfTheMapBeforeThePlannerIsTheMapsWork) {
  Rig rig("asaa", 0.0);  // no goal: the planner never runs, the field waits
  rig.RunTo(0.5);
  ASSERT_GE(rig.robot().debug().depth_frames, 10);
  ModuleTimer timer;
  rig.robot().SetTimer(&timer);
  timer.Start();
  const LocalMap& map = rig.robot().map();  // the frames' changes, pending until now
  const ModuleCpu read = timer.Stop();
  EXPECT_FALSE(map.DistanceFieldPending());
  const auto kMap = static_cast<std::size_t>(Module::kMap);
  EXPECT_GT(read.module_cpu_s[kMap], 0.0);  // the field's update, on the map's account
  EXPECT_EQ(read.calls[kMap], 0);            // not a call: counted with the frames
  // nothing pending: a second read is no map work at all
  timer.Start();
  (void)rig.robot().map();
  EXPECT_EQ(timer.Stop().module_cpu_s[kMap], 0.0);
}

// the target goes to the servo (body yaw held) or to the yaw setpoint
// (hinge held at 0), each under the one rate limit
TEST(Pipeline, TheGazeTargetReachesItsActuatorUnderTheRateLimit) {
  for (const std::string& paradigm : ParadigmNames()) {
    const bool servo = PartsOf(ParseParadigm(paradigm)).actuator == ActuatorKind::kServo;
    Rig rig(paradigm, 0.3);
    rig.robot().SetGoal(Eigen::Vector3d(2.0, 0.8, 1.5));
    const double rate = rig.robot().params().gaze_rate_max_rad_s;
    int steps = 0;
    rig.RunTo(1.0, [&](double, double prev_yaw, const HeadCommand& head) {
      ++steps;
      EXPECT_LE(std::abs(head.rate_rad_s), rate + 1e-12) << paradigm;
      if (servo) {
        EXPECT_EQ(rig.yaw(), 0.3) << paradigm;  // held at the first pose's yaw
      } else {
        EXPECT_LE(std::abs(AngleDiff(rig.yaw(), prev_yaw)), rate * 0.01 + 1e-12) << paradigm;
        EXPECT_EQ(rig.hinge(), 0.0) << paradigm;
      }
    });
    EXPECT_EQ(steps, 100);
    // a commanded gaze: from the next frame on, realised by the same actuator
    const double look_W = 2.0;
    rig.robot().SetGazeOverride(look_W);
    rig.RunTo(5.0);
    EXPECT_EQ(rig.robot().debug().gaze_target_yaw_W, look_W) << paradigm;
    const double camera_yaw_W = rig.yaw() + rig.hinge();
    EXPECT_LT(std::abs(AngleDiff(camera_yaw_W, look_W)), 0.02) << paradigm;
    if (servo) {
      EXPECT_NEAR(rig.hinge(), look_W - 0.3, 0.02) << paradigm;
    }
  }
}

// the velocity planner looks along the planned velocity, through either actuator
TEST(Pipeline, TheVelocityParadigmsLookAlongThePlannedVelocity) {
  for (const char* paradigm : {"rotating_velocity", "yaw_velocity"}) {
    Rig rig(paradigm, 0.0);
    rig.robot().SetGoal(Eigen::Vector3d(2.0, 0.8, 1.5));
    rig.RunTo(1.5);
    const FlightSetpoint& sp = rig.robot().debug().setpoint;
    ASSERT_GT(sp.v_W.head<2>().norm(), 0.2) << paradigm;
    // the target of the last depth frame, within the motion of one frame
    EXPECT_LT(std::abs(AngleDiff(rig.robot().debug().gaze_target_yaw_W, std::atan2(sp.v_W.y(), sp.v_W.x()))), 0.2)
        << paradigm;
  }
}

}  // namespace
}  // namespace asaa::core
