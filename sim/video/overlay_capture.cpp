#include "sim/video/overlay_capture.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/pipeline.hpp"
#include "core/units.hpp"
#include "sim/loop.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensors.hpp"

namespace asaa::sim {

namespace {

using ::asaa::core::kPi;
constexpr double kTrailS = 3.0;         // trail length (s)
constexpr double kFadeAfterS = 0.5;     // tracks unseen this long are faded (s)
constexpr double kPredictAheadS = 1.0;  // second predicted position (s)

double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

}  // namespace

void OverlayHistory::Update(const ClosedLoop& loop, const TaskState& task, bool trail_due) {
  const double t = loop.Time();
  if (task.collision_now) {
    ++collisions;
    last_collision_s = t;
  }
  if (task.crash_now) {
    ++crashes;
    last_crash_s = t;
    trail.clear();  // the robot was put back: no line across the jump
  }
  const SensorOutbox& out = loop.StepMessages();
  if (!out.depth_images.empty()) {
    const core::DepthImage& d = out.depth_images.back();
    last_depth = d.depth_m;
    last_depth_w = d.K.width;
    last_depth_h = d.K.height;
  }
  if (!out.detections.empty()) last_boxes = out.detections.back().boxes;
  if (trail.empty() || trail_due) {
    trail.emplace_back(t, loop.world().Quad().p_WB);
    while (trail.front().first < t - kTrailS) trail.pop_front();
  }
}

OverlayState CaptureOverlay(const ClosedLoop& loop, const TaskState& task, const OverlayHistory& history) {
  OverlayState s;
  const World& world = loop.world();
  const double t = loop.Time();
  const core::RobotSnapshot robot = loop.robot().Snapshot(t);
  s.t_s = t;
  s.paradigm = robot.paradigm;

  // robot (truth)
  const QuadState& q = world.Quad();
  s.p_WB = q.p_WB;
  s.body_yaw_rad = YawOf(q.q_WB.normalized().toRotationMatrix());
  const Eigen::Isometry3d T_WC = CameraPoseFromQuad(q, world.Vehicle());
  s.p_WC = T_WC.translation();
  s.head_yaw_W_rad = YawOf(T_WC.linear());
  s.hfov_rad = loop.sensors().Intrinsics().HorizontalFov();
  s.speed_mps = q.v_WB.norm();
  for (const auto& tp : history.trail) s.trail_W.push_back(tp.second);

  // planner: chosen primitive bright, the others faint
  const core::PlanResult& plan = robot.status.last_plan;
  s.candidates_from_W = s.p_WB;
  if (plan.has_path && plan.chosen >= 0) {
    const double T = plan.primitive.Duration();
    const int n = std::max(2, static_cast<int>(std::ceil(T / 0.05)) + 1);
    for (int i = 0; i < n; ++i) s.chosen_W.push_back(plan.primitive.Position(T * i / (n - 1)));
    s.candidates_from_W = plan.primitive.Position(0.0);
  }
  for (size_t i = 0; i < plan.candidates.size(); ++i) {
    if (static_cast<int>(i) == plan.chosen) continue;
    const core::PlanCandidate& c = plan.candidates[i];
    OverlayCandidate oc;
    oc.end_W = c.end_W;
    oc.status =
        !c.checked ? OverlayCandidate::Status::kUnchecked
                   : (c.safe ? OverlayCandidate::Status::kSafe : OverlayCandidate::Status::kUnsafe);
    s.candidates.push_back(oc);
  }
  s.has_goal = true;
  s.goal_W = task.goal_W;

  // tracker: the predictions the planner checks against (eq:Sigma)
  for (const core::ObstaclePrediction& o : robot.predictions) {
    OverlayTrack ot;
    ot.id = o.id;
    ot.p_now_W = o.CentreAt(t);
    ot.p_next_W = o.CentreAt(t + kPredictAheadS);
    ot.cov_now = o.CovarianceAt(t).topLeftCorner<2, 2>();
    ot.cov_next = o.CovarianceAt(t + kPredictAheadS).topLeftCorner<2, 2>();
    ot.radius_m = o.radius_m > 0.0 ? o.radius_m : 0.25;
    ot.ground_z_m = 0.0;
    ot.faded = t - o.last_seen_s > kFadeAfterS;
    s.tracks.push_back(ot);
  }

  // SUD, normalised to [0, 1]
  const double lo = robot.sud_l_min, hi = robot.sud_l_max;
  for (double v : robot.sud_values) s.sud_values.push_back(hi > lo ? (v - lo) / (hi - lo) : v);
  s.sud_dirs_rad = robot.sud_dirs_W;
  s.sud_step_rad = robot.sud_values.empty() ? 0.0 : 2.0 * kPi / static_cast<double>(robot.sud_values.size());

  // inset: the noisy depth the robot got last, or the truth frame before that
  if (history.last_depth_w > 0) {
    s.depth_width = history.last_depth_w;
    s.depth_height = history.last_depth_h;
    s.depth_m = history.last_depth;
  } else if (loop.sensors().LastFrame().width > 0) {
    const DepthIdFrame& f = loop.sensors().LastFrame();
    s.depth_width = f.width;
    s.depth_height = f.height;
    s.depth_m = f.depth_m;
  }
  s.boxes = history.last_boxes;
  s.max_depth_m = loop.sensors().Params().stereo.max_depth_m;

  s.collisions = history.collisions;
  s.crashes = history.crashes;
  s.since_collision_s = history.collisions > 0 ? t - history.last_collision_s : -1.0;
  s.since_crash_s = history.crashes > 0 ? t - history.last_crash_s : -1.0;
  return s;
}

}  // namespace asaa::sim
