#include "sim/meters/invariant_meter.hpp"

#include <cmath>
#include <cstdio>

#include "core/units.hpp"

namespace asaa::sim {
namespace {

std::string At(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", t_s);
  return buf;
}

}  // namespace

InvariantMeter::InvariantMeter(const LoopRates& rates, double hfov_rad, double view_range_m)
    : rates_(rates),
      hfov_rad_(hfov_rad),
      view_range_m_(view_range_m),
      tick_(kSampleHz, rates.physics_hz, "invariant checks") {
  depth_.period_s = 1.0 / rates.camera_hz;
  pose_.period_s = 1.0 / rates.pose_hz;
  encoder_.period_s = 1.0 / rates.encoder_hz;
}

void InvariantMeter::CheckStream(Stream* s, int count, double t_s) const {
  if (count != s->count) {
    s->count = count;
    s->changed_s = t_s;
    return;
  }
  // silent: since the last message (or the start, before the first)
  if (s->stopped_at_s < 0.0 && t_s - s->changed_s > kStoppedPeriods * s->period_s) s->stopped_at_s = t_s;
}

void InvariantMeter::Sample(const ClosedLoop& loop, const QuadState& q) {
  const std::int64_t k = loop.StepIndex();
  if (!tick_.At(k)) return;
  const double t = loop.Time();
  const double period = tick_.StepsToNext(k) / rates_.physics_hz;
  const core::PipelineDebug& dbg = loop.robot().debug();

  // people in view: inside the camera's FOV and range (the truth)
  const double cam_yaw = core::YawOf(q.q_WH);
  for (const PedestrianState& p : loop.world().Pedestrians()) {
    const Eigen::Vector2d d = p.p_W - q.p_WB.head<2>();
    if (d.norm() > view_range_m_) continue;
    if (!InHorizontalFov(d, cam_yaw, hfov_rad_)) continue;
    double& s = in_view_s_[p.id];
    s += period;
    if (s >= kInViewS && person_in_view_at_s_ < 0.0) person_in_view_at_s_ = t;
  }

  // the planner: a stretch with a goal to reach in which it checked no candidate
  const bool waiting = !dbg.has_goal || dbg.last_plan.goal_reached;
  if (waiting || dbg.candidates_checked != candidates_checked_) {
    candidates_checked_ = dbg.candidates_checked;
    no_candidate_since_s_ = t;
  } else if (no_candidate_at_s_ < 0.0 && t - no_candidate_since_s_ > kNoCandidateS) {
    no_candidate_at_s_ = no_candidate_since_s_;
  }

  // the input streams
  if (first_depth_s_ < 0.0 && dbg.depth_frames > 0) first_depth_s_ = t;
  CheckStream(&depth_, dbg.depth_msgs, t);
  CheckStream(&pose_, dbg.pose_msgs, t);
  CheckStream(&encoder_, dbg.head_angle_msgs, t);
}

void InvariantMeter::Finish(const ClosedLoop& loop, RunMetrics* m) const {
  const core::PipelineDebug& dbg = loop.robot().debug();
  if (person_in_view_at_s_ >= 0.0 && dbg.detections_frames > 0 && m->tracks_confirmed == 0) {
    m->Warn("tracker: no track was ever confirmed, though a pedestrian had been in view for " + At(kInViewS) +
            " at t = " + At(person_in_view_at_s_) + " and " + std::to_string(dbg.detections_frames) +
            " detection frames arrived (keys: tracker.confirm_hits, tracker.gate_chi2, rates.detector_latency_s, "
            "rates.image_delay_s, detector.*, lifting.*)");
  }
  if (dbg.depth_frames > 0 && dbg.map_insert_frames == 0) {
    m->Warn("map: " + std::to_string(dbg.depth_frames) + " depth frames from t = " + At(first_depth_s_) +
            " inserted nothing into the map (keys: map.max_range_m, map.min_range_m, map.pixel_stride, "
            "stereo.min_depth_m, stereo.max_depth_m, camera.*)");
  }
  if (no_candidate_at_s_ >= 0.0) {
    m->Warn("planner: no candidate was checked for " + At(kNoCandidateS) + " from t = " + At(no_candidate_at_s_) +
            " with a goal to reach (keys: rates.planner_hz, rates.pose_hz, pose.delay_s)");
  }
  const struct {
    const Stream& s;
    const char* what;
    const char* keys;
  } streams[] = {{depth_, "sensors: no depth image", "rates.camera_hz, rates.image_delay_s, camera.*"},
                 {pose_, "sensors: no pose", "rates.pose_hz, pose.delay_s"},
                 {encoder_, "sensors: no head encoder angle", "rates.encoder_hz"}};
  for (const auto& st : streams) {
    if (st.s.stopped_at_s < 0.0) continue;
    m->Warn(std::string(st.what) + " for " + std::to_string(kStoppedPeriods) + " periods (" +
            At(kStoppedPeriods * st.s.period_s) + ") at t = " + At(st.s.stopped_at_s) + " (keys: " + st.keys + ")");
  }
}

}  // namespace asaa::sim
