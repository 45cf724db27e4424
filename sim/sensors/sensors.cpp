#include "sim/sensors/sensors.hpp"
#include "core/units.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace asaa::sim {

namespace {
constexpr double kEps = 1e-9;
using ::asaa::core::kPi;

std::mt19937_64 SubRng(std::uint64_t seed, std::uint64_t stream) {
  std::seed_seq seq{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                    static_cast<std::uint32_t>(stream)};
  return std::mt19937_64(seq);
}
}  // namespace

void SensorOutbox::Clear() {
  poses.clear();
  autopilot.clear();
  head_angles.clear();
  depth_images.clear();
  detections.clear();
}

double CaptureCullDepth(const SensorParams& p, bool detect, double ped_bound_r) {
  if (!p.camera.range_cull) return std::numeric_limits<double>::infinity();
  const double det = detect && p.detector.enabled ? DetectorModel::CullDepth(p.detector, ped_bound_r) : 0.0;
  return std::max(p.stereo.max_depth_m, det);
}

Eigen::Isometry3d CameraPoseFromQuad(const QuadState& quad, const core::VehicleParams& vehicle) {
  Eigen::Isometry3d T_WH = Eigen::Isometry3d::Identity();
  T_WH.linear() = quad.q_WH.normalized().toRotationMatrix();
  T_WH.translation() = quad.p_WH;
  return T_WH * Eigen::Translation3d(vehicle.p_HC);
}

Sensors::Sensors(const SensorParams& params, double info_fov_rad, const WorldConfig& world,
                 const core::VehicleParams& vehicle, const Schedule& schedule, std::uint64_t seed)
    : p_(params),
      vehicle_(vehicle),
      K_(core::CameraIntrinsics::FromFov(params.camera.width, params.camera.height,
                                         core::DegToRad(params.camera.fov_deg))),
      K_info_(core::CameraIntrinsics::FromFov(params.camera.width, params.camera.height,
                                              info_fov_rad)),
      renderer_(std::make_unique<Renderer>(world, params.camera.width, params.camera.height,
                                           params.camera.render_threads, params.camera.near_m,
                                           params.camera.far_m)),
      depth_model_(params.stereo, K_),
      detector_(params.detector, K_),
      image_delay_s_(schedule.image_delay_s),
      detector_latency_s_(schedule.detector_latency_s),
      rng_depth_(SubRng(seed, 1)),
      rng_detect_(SubRng(seed, 2)),
      rng_pose_(SubRng(seed, 3)),
      cam_(schedule.camera),
      det_(schedule.detector),
      pose_(schedule.pose),
      autopilot_(schedule.autopilot),
      encoder_(schedule.encoder) {
  if (p_.stereo.mode == StereoMode::kSgbm) matcher_ = std::make_unique<StereoMatcher>(p_.stereo, K_);
}

Sensors::~Sensors() = default;

core::PoseStamped Sensors::NoisyPose(double t, const QuadState& quad, std::mt19937_64* rng) const {
  core::PoseStamped m;
  m.stamp_s = t;
  m.p_WB = quad.p_WB;
  m.q_WB = quad.q_WB;
  m.v_WB = quad.v_WB;
  m.w_B = quad.w_B;
  std::normal_distribution<double> g(0.0, 1.0);
  if (p_.pose.position_sigma_m > 0.0) {
    for (int i = 0; i < 3; ++i) m.p_WB[i] += p_.pose.position_sigma_m * g(*rng);
  }
  if (p_.pose.yaw_sigma_rad > 0.0) {
    m.q_WB = Eigen::AngleAxisd(p_.pose.yaw_sigma_rad * g(*rng), Eigen::Vector3d::UnitZ()) * m.q_WB;
  }
  if (p_.pose.velocity_sigma_mps > 0.0) {
    for (int i = 0; i < 3; ++i) m.v_WB[i] += p_.pose.velocity_sigma_mps * g(*rng);
  }
  if (p_.pose.attitude_sigma_rad > 0.0) {
    const double roll = p_.pose.attitude_sigma_rad * g(*rng), pitch = p_.pose.attitude_sigma_rad * g(*rng);
    m.q_WB = m.q_WB * Eigen::AngleAxisd(roll, Eigen::Vector3d::UnitX()) *
             Eigen::AngleAxisd(pitch, Eigen::Vector3d::UnitY());
  }
  return m;
}

void Sensors::Capture(std::int64_t step, double t, const QuadState& quad, const std::vector<PedestrianState>& peds) {
  auto mark = [this](core::Module m, bool cpu) {
    if (timer_ != nullptr) cpu ? timer_->MarkCpu(m) : timer_->Mark(m);
  };
  mark(core::Module::kOther, true);  // the work before the capture
  const Eigen::Isometry3d T_WC = CameraPoseFromQuad(quad, vehicle_);
  renderer_->SetPedestrians(peds);
  // the instance ids are rendered only for the captures the detector sees
  const bool detect = p_.detector.enabled && det_.Poll(step);
  const double cull_m = CaptureCullDepth(p_, detect, renderer_->PedestrianBoundRadius());
  if (detect) {
    renderer_->RenderDepthId(T_WC, K_, &frame_, cull_m);
  } else {
    renderer_->RenderDepth(T_WC, K_, &frame_, cull_m);
  }
  mark(core::Module::kRender, true);
  last_capture_s_ = t;
  core::DepthImage img;
  img.stamp_s = t + image_delay_s_;
  img.K = K_info_;  // the driver's camera info
  if (!spare_depth_.empty()) {  // a buffer of an image already delivered and consumed
    img.depth_m = std::move(spare_depth_.back());
    spare_depth_.pop_back();
  }
  const StereoMode mode = p_.stereo.mode;
  if (mode == StereoMode::kModel) {
    depth_model_.Apply(frame_, quad.w_WH.z(), &rng_depth_, &img.depth_m);
  } else if (mode == StereoMode::kIdeal) {
    img.depth_m.assign(frame_.depth_m.begin(), frame_.depth_m.end());
    for (float& z : img.depth_m) {
      if (z < p_.stereo.min_depth_m || z > p_.stereo.max_depth_m) z = 0.0f;
    }
  } else {
    renderer_->RenderColor(T_WC, K_, &left_);
    renderer_->RenderColor(RightCameraPose(T_WC, p_.stereo.baseline_m), K_, &right_);
    mark(core::Module::kRender, false);
    matcher_->Compute(left_, right_, &img.depth_m);
  }
  mark(core::Module::kNoise, true);
  pending_depth_.push_back(std::move(img));
  if (detect) {
    core::Detections d;
    d.image_stamp_s = t + image_delay_s_;
    d.arrival_s = t + detector_latency_s_;
    d.boxes = detector_.Detect(frame_, &rng_detect_, &peds, [&]() -> const DepthIdFrame& {
      renderer_->RenderDepthId(T_WC, K_, &full_frame_);
      return full_frame_;
    });
    pending_det_.push_back(std::move(d));
  }
}

void Sensors::Recycle(SensorOutbox* out) {
  // at most one spare per image in flight: no growth when the caller keeps none
  for (core::DepthImage& m : out->depth_images) {
    if (spare_depth_.size() <= pending_depth_.size()) spare_depth_.push_back(std::move(m.depth_m));
  }
  out->Clear();
}

void Sensors::Step(std::int64_t step, double t_s, const QuadState& quad, const std::vector<PedestrianState>& peds,
                   SensorOutbox* out) {
  if (p_.pose.delay_s > 0.0) {
    // the states of the last delay_s, for the delayed pose stream
    past_.emplace_back(t_s, quad);
    while (past_.size() > 1 && past_[1].first <= t_s - p_.pose.delay_s + kEps) past_.pop_front();
  }
  if (pose_.At(step)) {
    if (p_.pose.delay_s > 0.0) {
      out->poses.push_back(NoisyPose(past_.front().first, past_.front().second, &rng_pose_));
    } else {
      out->poses.push_back(NoisyPose(t_s, quad, &rng_pose_));
    }
  }
  if (autopilot_.At(step)) out->autopilot.push_back(NoisyPose(t_s, quad, &rng_pose_));
  if (encoder_.At(step)) {
    core::HeadAngleStamped a;
    a.stamp_s = t_s;
    const double res = core::DegToRad(p_.encoder.resolution_deg);
    a.angle_rad = res > 0.0 ? std::round(quad.head_angle_rad / res) * res : quad.head_angle_rad;
    out->head_angles.push_back(a);
  }
  if (cam_.At(step)) Capture(step, t_s, quad, peds);
  while (!pending_depth_.empty() && pending_depth_.front().stamp_s <= t_s + kEps) {
    out->depth_images.push_back(std::move(pending_depth_.front()));
    pending_depth_.pop_front();
  }
  while (!pending_det_.empty() && pending_det_.front().arrival_s <= t_s + kEps) {
    out->detections.push_back(std::move(pending_det_.front()));
    pending_det_.pop_front();
  }
}

}  // namespace asaa::sim
