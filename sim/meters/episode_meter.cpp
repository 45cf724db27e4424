#include "sim/meters/episode_meter.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/units.hpp"
#include "sim/meters/map_quality.hpp"

namespace asaa::sim {

EpisodeMeter::EpisodeMeter(const LoopRates& rates, double hfov_rad, double fov_range_m,
                           const Eigen::Vector3d& p_start_W)
    : dt_s_(1.0 / rates.physics_hz),
      hfov_rad_(hfov_rad),
      fov_range_m_(fov_range_m),
      clearance_(kClearanceHz, rates.physics_hz, "episode meter clearances"),
      coverage_(kCoverageHz, rates.physics_hz, "episode meter coverage"),
      p_prev_W_(p_start_W),
      min_static_m_(RunMetrics{}.min_clearance_static_m),
      min_pedestrian_m_(RunMetrics{}.min_clearance_pedestrian_m),
      p_start_W_(p_start_W) {}

void EpisodeMeter::Progress(const ClosedLoop& loop, const QuadState& q) {
  distance_m_ += (q.p_WB - p_prev_W_).norm();
  p_prev_W_ = q.p_WB;
  if (loop.robot().debug().hovering_no_path) hover_s_ += dt_s_;
}

void EpisodeMeter::Sample(const ClosedLoop& loop, const QuadState& q, core::ModuleTimer* timer) {
  // clearances (Bullet distance queries, timed as collisions)
  const std::int64_t k = loop.StepIndex();
  if (clearance_.At(k)) {
    timer->Mark(core::Module::kOther);
    min_static_m_ = std::min(min_static_m_, loop.world().ClearanceStatic());
    min_pedestrian_m_ = std::min(min_pedestrian_m_, loop.world().ClearancePedestrian());
    timer->Mark(core::Module::kCollisions);
    SampleNoPath(loop, q, clearance_.StepsToNext(k) * dt_s_);
  }

  // time each nearby pedestrian spends inside the camera's horizontal FOV
  if (!coverage_.At(k)) return;
  for (int id : loop.robot().Snapshot(loop.Time()).confirmed_track_ids) confirmed_ids_.insert(id);
  const double cam_yaw = core::YawOf(q.q_WH);
  const double period = coverage_.StepsToNext(k) * dt_s_;  // until the next sample
  for (const PedestrianState& p : loop.world().Pedestrians()) {
    const Eigen::Vector2d d = p.p_W - q.p_WB.head<2>();
    if (d.norm() > fov_range_m_) continue;
    auto& [in_range, in_fov] = fov_time_[p.id];
    in_range += period;
    if (InHorizontalFov(d, cam_yaw, hfov_rad_)) in_fov += period;
  }
  const Eigen::Vector2d v = q.v_WB.head<2>();
  if (v.norm() > 0.3) {
    flying_s_ += period;
    if (InHorizontalFov(v, cam_yaw, hfov_rad_)) flying_in_fov_s_ += period;
  }
}

void EpisodeMeter::SampleNoPath(const ClosedLoop& loop, const QuadState& q, double period_s) {
  if ((q.p_WB - p_start_W_).norm() > kLeftStartM) left_start_ = true;
  const core::PipelineDebug& dbg = loop.robot().debug();
  if (!dbg.hovering_no_path) return;
  // why: the reason that rejected the most candidates (the first of a tie); none rejected: no column
  const std::array<int, core::kNumPlanReasons> n = dbg.last_plan.RejectedByReason();
  int best = 0;
  for (int r = 1; r < core::kNumPlanReasons; ++r) {
    if (n[static_cast<std::size_t>(r)] > (best == 0 ? 0 : n[static_cast<std::size_t>(best)])) best = r;
  }
  if (best > 0) no_path_reason_s_[static_cast<std::size_t>(best - 1)] += period_s;
  // where: the first that holds
  int place = 3;
  const double d_min = loop.robot().params().planner.d_min_static_m;
  if (!left_start_) {
    place = 0;
  } else if (StaticSignedDistance(loop.world().Config(), q.p_WB, false) < d_min) {
    place = 1;
  } else {
    for (const PedestrianState& p : loop.world().Pedestrians()) {
      if ((p.p_W - q.p_WB.head<2>()).norm() <= kNearWalkerM) place = 2;
    }
  }
  no_path_place_s_[static_cast<std::size_t>(place)] += period_s;
}

void EpisodeMeter::Finish(const ClosedLoop& loop, RunMetrics* m) const {
  m->distance_m = distance_m_;
  m->min_clearance_static_m = min_static_m_;
  m->min_clearance_pedestrian_m = min_pedestrian_m_;
  m->mean_speed_mps = m->sim_time_s > 0.0 ? m->distance_m / m->sim_time_s : 0.0;
  m->hover_fraction = m->sim_time_s > 0.0 ? hover_s_ / m->sim_time_s : 0.0;
  for (std::size_t i = 0; i < no_path_reason_s_.size(); ++i)
    m->no_path_by_reason[i] = m->sim_time_s > 0.0 ? no_path_reason_s_[i] / m->sim_time_s : 0.0;
  for (std::size_t i = 0; i < no_path_place_s_.size(); ++i)
    m->no_path_by_place[i] = m->sim_time_s > 0.0 ? no_path_place_s_[i] / m->sim_time_s : 0.0;
  double fov_sum = 0.0;
  int fov_n = 0;
  for (const auto& [id, times] : fov_time_) {
    if (times.first < 1.0) continue;
    fov_sum += times.second / times.first;
    ++fov_n;
  }
  m->pedestrian_fov_fraction = fov_n > 0 ? fov_sum / fov_n : 0.0;
  m->flight_dir_fov_fraction = flying_s_ > 0.0 ? flying_in_fov_s_ / flying_s_ : 0.0;
  const core::PipelineDebug& dbg = loop.robot().debug();
  m->depth_frames = dbg.depth_frames;
  m->detection_frames = dbg.detections_frames;
  m->tracks_confirmed = static_cast<int>(confirmed_ids_.size());
  if (dbg.sync_failures > 0) {
    m->Warn(std::to_string(dbg.sync_failures) + " sensor messages dropped for lack of a synced pose");
  }
  // the robot's modules, mean CPU per call, from the loop's one timer
  const core::ModuleCpu cpu = loop.timer().Totals();
  for (const core::Module mod : {core::Module::kSud, core::Module::kGaze, core::Module::kTracker, core::Module::kMap,
                                 core::Module::kPlanner, core::Module::kControl})
    m->timings_us[core::ModuleName(mod)] = cpu.MeanUs(mod);
}

}  // namespace asaa::sim
