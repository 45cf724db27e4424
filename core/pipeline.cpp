#include "core/pipeline.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "core/units.hpp"

namespace asaa::core {
namespace {

constexpr std::size_t kMaxStoredImages = 32;

std::string AtTime(const std::string& what, double t_s) {
  char buf[48];
  std::snprintf(buf, sizeof(buf), " at t = %.3f s", t_s);
  return what + buf;
}

}  // namespace

const std::vector<std::string>& ParadigmNames() {
  static const std::vector<std::string> names{"asaa", "rotating_velocity", "yaw_planned",
                                              "yaw_velocity"};
  return names;
}

Paradigm ParseParadigm(const std::string& name) {
  const auto& names = ParadigmNames();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return static_cast<Paradigm>(i);
  }
  std::string valid;
  for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
  throw std::invalid_argument("unknown paradigm \"" + name + "\" (valid: " + valid + ")");
}

const char* ToString(Paradigm p) { return ParadigmNames()[static_cast<std::size_t>(p)].c_str(); }

ParadigmParts PartsOf(Paradigm p) {
  switch (p) {
    case Paradigm::kAsaa: return {"multi_objective", ActuatorKind::kServo};
    case Paradigm::kRotatingVelocity: return {"velocity", ActuatorKind::kServo};
    case Paradigm::kYawPlanned: return {"multi_objective", ActuatorKind::kBodyYaw};
    case Paradigm::kYawVelocity: return {"velocity", ActuatorKind::kBodyYaw};
  }
  throw std::invalid_argument("unknown paradigm");
}

GazeParts GazePartsOf(const PipelineParams& p) {
  if (p.policy.name.empty()) {
    const ParadigmParts parts = PartsOf(ParseParadigm(p.paradigm));
    return {parts.gaze_planner, parts.actuator};
  }
  if (p.policy.actuator.empty())
    throw std::invalid_argument("policy.actuator: a policy needs its actuator, servo or body_yaw");
  return {p.policy.name, ParseActuator(p.policy.actuator)};
}

Pipeline::Pipeline(const PipelineParams& params, const VehicleParams& vehicle, const RobotCalibration& calibration)
    : params_(params),
      vehicle_(vehicle),
      calibration_(calibration),
      sync_(params_.time_sync, calibration_.image_delay_s),
      sud_(params_.sud, params_.gaze.cost_form, calibration_.depth_range_m),
      policy_(MakeGazePolicy({GazePartsOf(params_).policy, params_.gaze, params_.policy.budget_s})),
      actuator_(MakeGazeActuator(GazePartsOf(params_).actuator, params_.servo, params_.gaze_rate_max_rad_s,
                                 calibration_.encoder_step_deg)),
      tracker_(params.tracker),
      map_(params.map),
      planner_(params.planner),
      controller_(params_.control, vehicle, calibration_.gravity_mps2) {}

RobotSnapshot Pipeline::Snapshot(double t_s) const {
  RobotSnapshot s;
  s.t_s = t_s;
  s.paradigm = params_.paradigm;
  s.status = debug_;
  s.predictions = tracker_.Predictions(t_s);
  for (const Track& tr : tracker_.Tracks()) {
    if (tr.confirmed) s.confirmed_track_ids.push_back(tr.id);
  }
  s.sud_values = sud_.Values();
  for (int i = 0; i < sud_.Size(); ++i) s.sud_dirs_W.push_back(sud_.Direction(i));
  s.sud_l_min = sud_.params().l_min;
  s.sud_l_max = sud_.params().l_max;
  return s;
}

void Pipeline::SetGoal(const Eigen::Vector3d& goal_W) {
  goal_W_ = goal_W;
  has_goal_ = true;
  debug_.has_goal = true;
}

void Pipeline::SetGazeOverride(std::optional<double> yaw_W) { gaze_override_yaw_W_ = yaw_W; }

void Pipeline::OnPose(const PoseStamped& pose) {
  ++debug_.pose_msgs;
  pose_ = pose;
  have_pose_ = true;
  sync_.AddPose(pose);
  if (!actuator_started_) {
    gaze_last_planned_ = actuator_->Start(YawOf(pose.q_WB));
    actuator_started_ = true;
  }
  if (!held_images_.empty()) ReleaseHeldImages();
}

void Pipeline::OnAutopilotState(const PoseStamped& state) {
  state_ = state;
  have_state_ = true;
}

void Pipeline::OnHeadAngle(const HeadAngleStamped& angle) {
  ++debug_.head_angle_msgs;
  angle_ = angle;
  have_angle_ = true;
  sync_.AddHeadAngle(angle);
  if (!held_images_.empty()) ReleaseHeldImages();
}

Eigen::Isometry3d Pipeline::CameraPose(const PoseStamped& pose, double head_angle_rad) const {
  Eigen::Isometry3d T_WB = Eigen::Isometry3d::Identity();
  T_WB.linear() = pose.q_WB.normalized().toRotationMatrix();
  T_WB.translation() = pose.p_WB;
  Eigen::Isometry3d T_BH = Eigen::Isometry3d::Identity();
  T_BH.translation() = vehicle_.p_BH;
  T_BH.linear() = Eigen::AngleAxisd(head_angle_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  Eigen::Isometry3d T_HC = Eigen::Isometry3d::Identity();
  T_HC.translation() = vehicle_.p_HC;
  return T_WB * T_BH * T_HC;
}

SyncStatus Pipeline::SyncFor(double image_stamp_s, PoseStamped* pose, double* head_angle_rad, double* t_capture) {
  *t_capture = image_stamp_s - calibration_.image_delay_s;
  if (!params_.use_time_sync) {
    if (!have_pose_ || !have_angle_) return SyncStatus::kEmpty;
    *pose = pose_;
    *head_angle_rad = angle_.angle_rad;
    return SyncStatus::kOk;
  }
  const SyncedState s = sync_.Query(image_stamp_s);
  if (s.status != SyncStatus::kOk) return s.status;
  *pose = s.pose;
  *head_angle_rad = s.head_angle_rad;
  *t_capture = s.t_corrected_s;
  return SyncStatus::kOk;
}

void Pipeline::OnDepth(const DepthImage& image) {
  ++debug_.depth_msgs;
  if (!held_images_.empty()) {
    // images are used in order: this one waits behind the held ones
    held_images_.push_back(image);
    ReleaseHeldImages();
    return;
  }
  const SyncStatus status = UseDepth(image);
  if (status == SyncStatus::kNotYetArrived || status == SyncStatus::kEmpty) {
    // the pose or angle of its capture time is still to come (a pose stream
    // slower than the image's): held until it is here, as message_filters would
    held_images_.push_back(image);
  } else if (status != SyncStatus::kOk) {
    CountDropped(image.stamp_s);
  }
}

void Pipeline::CountDropped(double stamp_s) {
  // before the first image in use: the start-up (the pose queue does not reach back that far yet)
  if (!used_image_ || stamp_s < first_used_stamp_s_) {
    ++debug_.startup_drops;
  } else {
    ++debug_.sync_failures;
  }
}

void Pipeline::ReleaseHeldImages() {
  while (!held_images_.empty()) {
    const DepthImage& front = held_images_.front();
    // an image held longer than the sync window will not be used
    const bool stale = held_images_.back().stamp_s - front.stamp_s > params_.time_sync.window_s ||
                       held_images_.size() > kMaxStoredImages;
    const SyncStatus status = stale ? SyncStatus::kTooOld : UseDepth(front);
    if (status == SyncStatus::kNotYetArrived || status == SyncStatus::kEmpty) return;
    if (status != SyncStatus::kOk) CountDropped(front.stamp_s);
    held_images_.pop_front();
  }
}

SyncStatus Pipeline::UseDepth(const DepthImage& image) {
  PoseStamped pose;
  double head_angle = 0.0, t_capture = 0.0;
  const SyncStatus status = SyncFor(image.stamp_s, &pose, &head_angle, &t_capture);
  if (status != SyncStatus::kOk) return status;
  if (!used_image_) {
    used_image_ = true;
    first_used_stamp_s_ = image.stamp_s;
  }
  ++debug_.depth_frames;
  const Eigen::Isometry3d T_WC = CameraPose(pose, head_angle);

  // map: recentre, insert with tracked pedestrians boxed out (the distance
  // field waits for the planner, StepPlanner)
  {
    const ModuleScope timed(timer_, Module::kMap);
    const std::vector<Eigen::AlignedBox3d> exclusion_W =
        ExclusionBoxes(tracker_.Predictions(t_capture), t_capture, params_.map);
    map_.Recenter(pose.p_WB);
    map_.InsertDepth(image, T_WC, exclusion_W);
    if (map_.LastInsertedEnds() > 0) ++debug_.map_insert_frames;
  }

  // kept for lifting late detections; the oldest buffer is reused, not freed
  if (images_.size() >= kMaxStoredImages) {
    images_.push_back(std::move(images_.front()));
    images_.pop_front();
    StoredImage& s = images_.back();
    s.image = image;  // copy into the buffer's capacity
    s.T_WC = T_WC;
    s.t_capture_s = t_capture;
  } else {
    images_.push_back({image, T_WC, t_capture});
  }

  if (!pending_detections_.empty()) LiftPendingDetections();

  // SUD and gaze at the camera rate
  UpdateGaze(image.stamp_s, pose, head_angle, image.K.HorizontalFov());
  return SyncStatus::kOk;
}

void Pipeline::UpdateGaze(double t_s, const PoseStamped& synced_pose, double synced_angle,
                          double hfov_rad) {
  // SUD: coverage of the frame just seen, displacement since the last update
  const double camera_yaw_W = WrapPi(YawOf(synced_pose.q_WB) + synced_angle);
  {
    const ModuleScope timed(timer_, Module::kSud);
    if (!sud_initialised_) {
      sud_last_p_W_ = synced_pose.p_WB;
      sud_initialised_ = true;
    }
    sud_.Update(synced_pose.p_WB - sud_last_p_W_, camera_yaw_W, hfov_rad, pose_.v_WB.head<2>());
    sud_last_p_W_ = synced_pose.p_WB;
  }
  debug_.camera_yaw_W = camera_yaw_W;

  // gaze planning from the newest state: what the robot knows, to the policy
  const ModuleScope timed(timer_, Module::kGaze);
  const double body_yaw = YawOf(pose_.q_WB);
  GazeObservation obs;
  obs.t_s = t_s;
  obs.p_W = pose_.p_WB;
  obs.v_W = pose_.v_WB;
  obs.body_yaw_W = body_yaw;
  obs.hinge_rad = angle_.angle_rad;
  obs.camera_yaw_W = WrapPi(body_yaw + angle_.angle_rad);
  obs.has_goal = has_goal_;
  obs.goal_W = goal_W_;
  if (has_plan_) obs.v_planned_W = CurrentSetpoint(t_s).v_W;
  obs.v_planned_W.z() = 0.0;
  obs.has_path = debug_.has_path;
  obs.chosen_dir_W = chosen_dir_W_;
  for (int i = 0; i < sud_.Size(); ++i) obs.sud_dirs_W.push_back(sud_.Direction(i));
  obs.sud_values = sud_.Values();
  obs.sud_l_min = sud_.params().l_min;
  obs.sud_l_max = sud_.params().l_max;
  for (const ObstaclePrediction& o : tracker_.Predictions(t_s)) {
    GazeTrack g;
    g.id = o.id;
    g.p_W = o.CentreAt(t_s);
    g.v_W = o.v_W;
    g.P_W = o.CovarianceAt(t_s);
    g.radius_m = o.radius_m;
    g.height_m = o.height_m;
    g.last_seen_s = o.last_seen_s;
    obs.tracks.push_back(g);
  }
  obs.hfov_rad = hfov_rad;
  obs.rate_max_rad_s = actuator_->RateMax();
  obs.actuator = actuator_->Kind();
  obs.last_target_yaw_W = debug_.gaze_target_yaw_W;
  obs.sud = &sud_;
  obs.coordinate = actuator_->Coordinate();
  obs.current_rad = actuator_->Current(body_yaw, angle_.angle_rad);
  obs.last_planned_rad = gaze_last_planned_;
  obs.v_max_mps = params_.planner.speed_mps;
  // the policy's target, or a commanded gaze (a world yaw) instead
  GazeTarget target;
  try {
    target = policy_->Plan(obs);
  } catch (const std::exception& e) {
    throw GazePolicyError(AtTime("gaze policy \"" + policy_->Name() + "\" failed", t_s) + ": " + e.what());
  }
  if (!std::isfinite(target.yaw_W) || (target.angle_rad && !std::isfinite(*target.angle_rad)))
    throw GazePolicyError(AtTime("gaze policy \"" + policy_->Name() + "\" returned a non-finite target", t_s));
  if (gaze_override_yaw_W_) target = GazeTarget{WrapPi(*gaze_override_yaw_W_), std::nullopt};
  gaze_last_planned_ = actuator_->SetTarget(target, body_yaw, angle_.angle_rad);
  debug_.gaze_target_yaw_W = target.yaw_W;
  last_obs_ = std::move(obs);
}

void Pipeline::OnDetections(const Detections& detections) {
  ++debug_.detections_frames;
  const StoredImage* match = nullptr;
  for (const StoredImage& s : images_) {
    if (std::abs(s.image.stamp_s - detections.image_stamp_s) < 1e-9) match = &s;
  }
  if (match != nullptr) {
    LiftAndTrack(detections, *match);
    return;
  }
  // a detector that answers before its image arrives: held until the image is
  // here (OnDepth), unless the image is already past
  const bool image_to_come = images_.empty() || detections.image_stamp_s > images_.back().image.stamp_s;
  if (!image_to_come) {
    CountDropped(detections.image_stamp_s);
    return;
  }
  if (pending_detections_.size() >= kMaxStoredImages) {
    CountDropped(pending_detections_.front().image_stamp_s);
    pending_detections_.pop_front();
  }
  pending_detections_.push_back(detections);
}

void Pipeline::LiftAndTrack(const Detections& detections, const StoredImage& match) {
  const ModuleScope timed(timer_, Module::kTracker);
  std::vector<LiftedObstacle> lifted;
  for (const BoundingBox& box : detections.boxes) {
    std::optional<LiftedObstacle> o = LiftDetection(box, match.image, match.T_WC, params_.lifting, calibration_.depth_range_m);
    if (!o) continue;
    o->stamp_s = match.t_capture_s;
    const LiftingParams& lp = params_.lifting;
    if (lp.person_on_floor && box.label == 0) {
      const double top = o->p_W.z() + 0.5 * o->height_m;
      if (top > lp.max_person_height_m || top < 0.5 * lp.min_person_height_m) continue;
      o->height_m = std::max(top, lp.min_person_height_m);
      o->p_W.z() = 0.5 * o->height_m;
    }
    lifted.push_back(*o);
  }
  tracker_.Update(match.t_capture_s, lifted);
}

void Pipeline::LiftPendingDetections() {
  // every held detection frame of the newest image; older ones will not match
  const StoredImage& newest = images_.back();
  while (!pending_detections_.empty() &&
         pending_detections_.front().image_stamp_s <= newest.image.stamp_s + 1e-9) {
    const Detections d = std::move(pending_detections_.front());
    pending_detections_.pop_front();
    if (std::abs(d.image_stamp_s - newest.image.stamp_s) < 1e-9) {
      LiftAndTrack(d, newest);
    } else {
      CountDropped(d.image_stamp_s);
    }
  }
}

void Pipeline::UpdateMapField() const {
  if (!map_.DistanceFieldPending()) return;
  const ModuleScope timed(timer_, Module::kMap, true, ScopeCall::kPartOfCalls);
  map_.UpdateDistanceField();
}

const LocalMap& Pipeline::map() const {
  UpdateMapField();
  return map_;
}

void Pipeline::StepPlanner(double t_s) {
  if (!have_pose_ || !has_goal_) return;
  // the distance field of the frames since the last plan, at once (the
  // field is the same as one brought up to date after each frame)
  UpdateMapField();
  const ModuleScope timed(timer_, Module::kPlanner);
  PlannerState s;
  s.p_W = pose_.p_WB;
  s.v_W = pose_.v_WB;
  s.a_W = has_plan_ ? plan_.Acceleration(std::clamp(t_s - plan_t0_s_, 0.0, plan_.Duration()))
                    : Eigen::Vector3d::Zero();
  debug_.obstacles = tracker_.Predictions(t_s);
  PlanResult r = planner_.Plan(t_s, s, goal_W_, map_, debug_.obstacles);
  if (r.has_path) {
    const Eigen::Vector3d to_end = r.candidates[static_cast<std::size_t>(r.chosen)].end_W - s.p_W;
    chosen_dir_W_ = std::atan2(to_end.y(), to_end.x());
    plan_ = r.primitive;
    plan_t0_s_ = t_s;
    has_plan_ = true;
    hover_set_ = false;
  } else {
    // hover where the robot is until a path is found
    if (!hover_set_) {
      hover_p_W_ = pose_.p_WB;
      hover_set_ = true;
    }
    has_plan_ = false;
  }
  for (const PlanCandidate& c : r.candidates) debug_.candidates_checked += c.checked ? 1 : 0;
  debug_.has_path = r.has_path;
  debug_.hovering_no_path = !r.has_path;
  debug_.last_plan = std::move(r);
  debug_.last_plan_t_s = t_s;
}

FlightSetpoint Pipeline::CurrentSetpoint(double t_s) const {
  FlightSetpoint sp;
  if (has_plan_) {
    const double T = plan_.Duration();
    const double tr = t_s - plan_t0_s_;
    if (tr <= T) {
      sp.p_W = plan_.Position(tr);
      sp.v_W = plan_.Velocity(tr);
      sp.a_W = plan_.Acceleration(tr);
    } else {
      // past the end: continue at the end velocity (replanning catches up)
      sp.v_W = plan_.Velocity(T);
      sp.p_W = plan_.Position(T) + sp.v_W * (tr - T);
      sp.a_W.setZero();
    }
  } else {
    sp.p_W = hover_set_ ? hover_p_W_ : (have_state_ ? state_.p_WB : pose_.p_WB);
    sp.v_W.setZero();
    sp.a_W.setZero();
  }
  return sp;
}

RotorCommand Pipeline::StepControl(double t_s, double dt_s) {
  if (!have_state_) {
    RotorCommand hover;
    hover.omega_rad_s.fill(vehicle_.HoverOmega(calibration_.gravity_mps2));
    return hover;
  }
  const ModuleScope timed(timer_, Module::kControl, false);  // 250 Hz: the steady clock only
  FlightSetpoint sp = CurrentSetpoint(t_s);
  if (!hover_set_ && !has_plan_) {
    // before the first plan: hold the position first seen
    hover_p_W_ = state_.p_WB;
    hover_set_ = true;
    sp.p_W = hover_p_W_;
  }
  actuator_->StepYaw(dt_s, &sp);  // the held yaw, or the gaze target under the rate limit
  debug_.setpoint = sp;
  return controller_.Update(dt_s, state_, sp);
}

HeadCommand Pipeline::StepServo(double /*t_s*/, double dt_s) {
  if (!have_angle_) return {};
  return actuator_->StepHead(dt_s, angle_.angle_rad);
}

void Pipeline::ResetMotion(double /*t_s*/) {
  has_plan_ = false;
  hover_set_ = false;
  controller_.Reset();
  debug_.has_path = false;
  actuator_->Reset(have_pose_ ? std::optional<double>(YawOf(pose_.q_WB)) : std::nullopt);
}

}  // namespace asaa::core
