#include "sim/meters/encounter_meter.hpp"

#include <algorithm>
#include <cmath>

#include "core/units.hpp"
#include "sim/meters/map_quality.hpp"

namespace asaa::sim {
namespace {

constexpr double kLookBackS = 0.5;     // "before": the state this long before first contact (s)
constexpr double kWindowS = 1.0;       // "in the last 1 s" (s)
constexpr double kHistoryS = 1.5;      // snapshots kept (s)
constexpr double kOccupancyKeepS = 0.8;
constexpr double kTrackRadiusM = 0.5;  // a confirmed track this close to the person: tracked (m)
constexpr double kCrawlSpeedMps = 0.3; // horizontal speed below this: hovering or crawling (m/s)
constexpr double kFlyingSpeedMps = 0.3;
constexpr double kRecallRadiusM = 2.0;  // map recall over true surfaces this close to the robot (m)

}  // namespace

EncounterMeter::EncounterMeter(const WorldConfig& world, double hfov_rad, double fov_range_m)
    : world_(world), hfov_rad_(hfov_rad), fov_range_m_(fov_range_m) {}

bool EncounterMeter::InFov(const Snapshot& s, const Eigen::Vector2d& p_W) const {
  const Eigen::Vector2d d = p_W - s.p_W.head<2>();
  if (d.norm() > fov_range_m_) return false;
  return InHorizontalFov(d, s.camera_yaw_W, hfov_rad_);
}

void EncounterMeter::TakeSnapshot(const ClosedLoop& loop) {
  const double t = loop.Time();
  const QuadState& q = loop.world().Quad();
  const core::RobotSnapshot robot = loop.robot().Snapshot(t);
  Snapshot s;
  s.t_s = t;
  s.p_W = q.p_WB;
  s.v_W = q.v_WB;
  s.camera_yaw_W = core::YawOf(q.q_WH);
  s.has_path = robot.status.has_path;
  double d = -1.0;
  s.map_distance_m = loop.robot().map().Distance(q.p_WB, &d) ? d : -1.0;
  s.clearance_static_m = loop.world().ClearanceStatic();
  for (const core::ObstaclePrediction& o : robot.predictions) s.tracks_W.push_back(o.CentreAt(t));
  for (const PedestrianState& p : loop.world().Pedestrians()) {
    if ((p.p_W - q.p_WB.head<2>()).norm() < 10.0) s.peds[p.id] = Eigen::Vector4d(p.p_W.x(), p.p_W.y(), p.v_W.x(), p.v_W.y());
  }
  s.rejected = robot.status.last_plan.RejectedByReason();
  history_.push_back(std::move(s));
  while (history_.size() > 1 && history_.front().t_s < t - kHistoryS) history_.pop_front();
}

const EncounterMeter::Snapshot& EncounterMeter::SnapshotAt(double t_s) const {
  const Snapshot* best = &history_.front();
  for (const Snapshot& s : history_) {
    if (s.t_s <= t_s + 1e-9) best = &s;
  }
  return *best;
}

bool EncounterMeter::HadPathAt(double t_s) const {
  bool v = false;
  for (const auto& [t, has] : path_changes_) {
    if (t > t_s + 1e-9) break;
    v = has;
  }
  return v;
}

void EncounterMeter::OnStep(const ClosedLoop& loop, const std::vector<CollisionEvent>& events) {
  collision_now_ = crash_now_ = false;
  const double t = loop.Time();
  const std::int64_t k = loop.StepIndex();
  if (!started_) {
    const double physics_hz = loop.setup().rates.physics_hz;
    snapshot_tick_ = Ticker(20.0, physics_hz, "encounter meter snapshots");
    occupancy_tick_ = Ticker(10.0, physics_hz, "encounter meter occupancy");
    quality_tick_ = Ticker(1.0, physics_hz, "encounter meter map quality");
    started_ = true;
  }
  // the planner's flag at every change, so "had a path at first contact" is exact
  const bool has_path = loop.robot().debug().has_path;
  if (path_changes_.empty() || path_changes_.back().second != has_path) path_changes_.emplace_back(t, has_path);
  if (path_changes_.size() > 64) {
    // keep the changes of the last few seconds, and the one in force before them
    auto it = std::find_if(path_changes_.begin(), path_changes_.end(),
                           [&](const std::pair<double, bool>& c) { return c.first >= t - 3.0; });
    if (it != path_changes_.begin()) path_changes_.erase(path_changes_.begin(), it - 1);
  }
  if (history_.empty() || snapshot_tick_.At(k)) TakeSnapshot(loop);
  if (occupancy_.empty() || occupancy_tick_.At(k)) {
    if (occupancy_.size() > 1 && occupancy_.front().t_s < t - kOccupancyKeepS) {
      occupancy_.push_back(std::move(occupancy_.front()));  // reuse the oldest buffer
      occupancy_.pop_front();
    } else {
      occupancy_.emplace_back();
    }
    occupancy_.back().t_s = t;
    loop.robot().map().CopyOccupancy(&occupancy_.back().bits);
    // the walkers' bodies, kept kWalkerPathS
    while (!walkers_.empty() && walkers_.front().first < t - kWalkerPathS - 1e-9) walkers_.pop_front();
    std::vector<Eigen::Vector4d> bodies;
    for (const PedestrianState& p : loop.world().Pedestrians())
      bodies.emplace_back(p.p_W.x(), p.p_W.y(), p.radius_m, p.height_m);
    walkers_.emplace_back(t, std::move(bodies));
  }
  // the map against the truth, at 1 Hz
  if (quality_tick_.At(k)) {
    const double margin = loop.robot().map().Resolution();  // a voxel beyond the body
    const MapQualitySample q =
        MeasureMapQuality(loop.robot().map(), world_, loop.world().Quad().p_WB, kRecallRadiusM, {},
                          [&](const Eigen::Vector3d& c_W) { return InWalkerPath(c_W, margin); });
    precision_sum_ += q.Precision();
    if (q.occupied > 0) {
      false_pedestrian_sum_ += static_cast<double>(q.false_pedestrian) / q.occupied;
      false_near_static_sum_ += static_cast<double>(q.false_near_static) / q.occupied;
      false_floating_sum_ += static_cast<double>(q.false_floating) / q.occupied;
    }
    ++precision_n_;
    if (q.surface_seen > 0) {
      recall_sum_ += q.Recall();
      ++recall_n_;
    }
  }

  for (const CollisionEvent& e : events) {
    auto open = open_.find(e.encounter_id);
    if (e.escalation) {
      ++crashes_;
      crash_now_ = true;
      if (open != open_.end()) records_[open->second].crash = true;
      continue;
    }
    if (e.severe) {
      ++crashes_;
      crash_now_ = true;
    } else {
      ++contact_episodes_;
    }
    if (e.new_encounter || open == open_.end()) {
      Begin(loop, e);
      collision_now_ = collision_now_ || !e.severe;
    } else {
      CollisionRecord& r = records_[open->second];
      ++r.contact_episodes;
      r.crash = r.crash || e.severe;
      r.relative_speed_mps = std::max(r.relative_speed_mps, e.normal_speed_mps);
    }
  }
}

void EncounterMeter::Begin(const ClosedLoop& loop, const CollisionEvent& e) {
  const double t0 = e.t_s, tb = t0 - kLookBackS;
  const Snapshot& s0 = SnapshotAt(t0);
  const Snapshot& sb = SnapshotAt(tb);
  const bool pedestrian = e.kind == "pedestrian";
  CollisionRecord r;
  r.t_s = t0;
  r.kind = e.kind;
  if (pedestrian) {
    r.object = "pedestrian " + std::to_string(e.other_id);
  } else if (e.kind == "ground") {
    r.object = "ground";
  } else {
    const size_t i = static_cast<size_t>(e.other_id);
    r.object = i < world_.objects.size() && !world_.objects[i].name.empty() ? world_.objects[i].name
                                                                             : "object " + std::to_string(e.other_id);
  }
  r.contact_episodes = 1;
  r.counted = !e.severe;
  r.crash = e.severe;
  r.relative_speed_mps = e.normal_speed_mps;
  r.robot_speed_mps = s0.v_W.norm();
  r.had_path = HadPathAt(t0);
  r.hovering = !r.had_path;

  // where the object was: a person from the snapshots (the truth now if it
  // was beyond their reach), a static thing at its contact point
  double ped_radius = 0.0;
  Eigen::Vector4d ped_now(e.p_W.x(), e.p_W.y(), 0.0, 0.0);
  for (const PedestrianState& p : loop.world().Pedestrians()) {
    if (p.id == e.other_id) {
      ped_now << p.p_W, p.v_W;
      ped_radius = p.radius_m;
    }
  }
  auto object_at = [&](const Snapshot& s) -> Eigen::Vector4d {
    if (!pedestrian) return Eigen::Vector4d(e.p_W.x(), e.p_W.y(), 0.0, 0.0);
    const auto it = s.peds.find(e.other_id);
    return it != s.peds.end() ? it->second : ped_now;
  };
  const Eigen::Vector4d ob = object_at(sb);

  // what the robot saw
  const Eigen::Vector2d v_b = sb.v_W.head<2>();
  r.flight_dir_in_fov = v_b.norm() > kFlyingSpeedMps ? (InFov(sb, sb.p_W.head<2>() + v_b) ? 1 : 0) : -1;
  for (const Snapshot& s : history_) {
    if (s.t_s < t0 - kWindowS - 1e-9 || s.t_s > t0 + 1e-9) continue;
    if (InFov(s, object_at(s).head<2>())) r.object_in_fov_1s = true;
  }
  r.map_distance_m = sb.map_distance_m;
  if (pedestrian) {
    r.true_clearance_m = (ob.head<2>() - sb.p_W.head<2>()).norm() - ped_radius;
    r.tracked = 0;
    for (const Eigen::Vector3d& c : sb.tracks_W) {
      if ((c.head<2>() - ob.head<2>()).norm() <= kTrackRadiusM) r.tracked = 1;
    }
  } else {
    r.true_clearance_m = sb.clearance_static_m;
    const OccupancyAt* occ = occupancy_.empty() ? nullptr : &occupancy_.front();
    for (const OccupancyAt& o : occupancy_) {
      if (o.t_s <= tb + 1e-9) occ = &o;
    }
    r.surface_in_map = occ != nullptr && occ->bits.NearOccupied(e.p_W, 1) ? 1 : 0;
  }

  // who closed the gap: velocities along the line between them, before
  const Eigen::Vector2d line = ob.head<2>() - sb.p_W.head<2>();
  if (line.norm() > 1e-9) {
    const Eigen::Vector2d u = line.normalized();
    r.robot_closing_mps = v_b.dot(u);
    r.object_closing_mps = -ob.tail<2>().dot(u);
  }

  // why the planner found no path, if it did not in the last 1 s
  std::array<double, core::kNumPlanReasons> rejected{};
  double total = 0.0;
  for (const Snapshot& s : history_) {
    if (s.t_s < t0 - kWindowS - 1e-9 || s.t_s > t0 + 1e-9 || s.has_path) continue;
    r.no_path_last_1s = true;
    for (int i = 1; i < core::kNumPlanReasons; ++i) {
      rejected[i] += s.rejected[i];
      total += s.rejected[i];
    }
  }
  r.rejected_share.assign(core::kNumPlanReasons, 0.0);
  if (total > 0.0) {
    for (int i = 1; i < core::kNumPlanReasons; ++i) r.rejected_share[i] = rejected[i] / total;
  }

  // the cause: the first rule that holds (results/README.md)
  const bool still = s0.v_W.head<2>().norm() < kCrawlSpeedMps;
  if (pedestrian) {
    if (still && r.object_closing_mps > r.robot_closing_mps) {
      r.cause = "hover";
    } else {
      r.cause = r.tracked == 1 ? "tracked_pedestrian" : "untracked_pedestrian";
    }
  } else {
    r.cause = r.surface_in_map == 1 ? "mapped_static" : "unseen_static";
  }
  open_[e.encounter_id] = records_.size();
  records_.push_back(std::move(r));
}

void EncounterMeter::Finish(RunMetrics* m) const {
  m->collisions = m->collisions_moving = m->collisions_static = m->collisions_pedestrian = 0;
  m->collisions_by_cause.clear();
  for (const std::string& c : CollisionCauses()) m->collisions_by_cause[c] = 0;
  for (const CollisionRecord& r : records_) {
    if (!r.counted) continue;
    ++m->collisions;
    if (r.had_path) ++m->collisions_moving;
    if (r.kind == "pedestrian") {
      ++m->collisions_pedestrian;
    } else {
      ++m->collisions_static;
    }
    ++m->collisions_by_cause[r.cause];
  }
  m->contact_episodes = contact_episodes_;
  m->crashes = crashes_;
  m->collision_records = records_;
  m->map_precision = precision_n_ > 0 ? precision_sum_ / precision_n_ : 0.0;
  m->map_recall = recall_n_ > 0 ? recall_sum_ / recall_n_ : 0.0;
  m->map_false_pedestrian = precision_n_ > 0 ? false_pedestrian_sum_ / precision_n_ : 0.0;
  m->map_false_near_static = precision_n_ > 0 ? false_near_static_sum_ / precision_n_ : 0.0;
  m->map_false_floating = precision_n_ > 0 ? false_floating_sum_ / precision_n_ : 0.0;
}

bool EncounterMeter::InWalkerPath(const Eigen::Vector3d& c_W, double margin_m) const {
  for (const auto& [t, bodies] : walkers_) {
    for (const Eigen::Vector4d& b : bodies) {
      if (c_W.z() > b[3] + margin_m || c_W.z() < -margin_m) continue;
      const double r = b[2] + margin_m;
      if ((c_W.head<2>() - b.head<2>()).squaredNorm() <= r * r) return true;
    }
  }
  return false;
}

}  // namespace asaa::sim
