#include "sim/video/video.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <functional>
#include <mutex>
#include <sstream>
#include <stdexcept>
#include <thread>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "core/pipeline.hpp"
#include "sim/loop.hpp"
#include "sim/render/renderer.hpp"
#include "sim/sensors/sensors.hpp"
#include "sim/video/ffmpeg.hpp"
#include "sim/io/file.hpp"
#include "core/units.hpp"

#include <fcntl.h>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
constexpr double kTickEps = 1e-6;       // slack on the clip and still times (s)
constexpr double kTrailHz = 30.0;       // trail points (Hz)
constexpr double kTrailS = 3.0;         // trail length (s)
constexpr double kFadeAfterS = 0.5;     // tracks unseen this long are faded (s)
constexpr double kPredictAheadS = 1.0;  // second predicted position (s)

double YawOf(const Eigen::Matrix3d& R) { return std::atan2(R(1, 0), R(0, 0)); }

using ::asaa::core::WrapPi;

}  // namespace


void ParseVideoSize(const std::string& wxh, VideoOptions* options) {
  int w = 0, h = 0;
  char x = 0, rest = 0;
  std::istringstream is(wxh);
  if (!(is >> w >> x >> h) || (x != 'x' && x != 'X') || (is >> rest)) {
    throw std::invalid_argument("video size \"" + wxh + "\": expected WxH, e.g. 1280x720");
  }
  options->width = w;
  options->height = h;
}

std::string StillFileName(double t_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "still_%.1f.png", t_s);
  return buf;
}

// feeds frames to ffmpeg on a worker thread, in order, at most kQueue frames behind
struct VideoRecorder::Writer {
  static constexpr size_t kQueue = 4;
  std::unique_ptr<FfmpegProcess> ffmpeg;
  std::thread worker;
  std::mutex mu;
  std::condition_variable has_frame, has_space;
  std::deque<cv::Mat> queue;
  bool stop = false;
  std::atomic<int> write_errno{0};  // of the first failed write; later frames are dropped

  void Start() {
    worker = std::thread([this] {
      for (;;) {
        cv::Mat f;
        {
          std::unique_lock<std::mutex> lk(mu);
          has_frame.wait(lk, [this] { return stop || !queue.empty(); });
          if (queue.empty()) return;
          f = std::move(queue.front());
          queue.pop_front();
        }
        has_space.notify_one();
        if (write_errno.load() != 0) continue;
        const int err = ffmpeg->Write(f);
        if (err != 0) write_errno.store(err);
      }
    });
  }
  [[nodiscard]] bool Failed() const { return write_errno.load() != 0; }
  void Push(cv::Mat f) {
    std::unique_lock<std::mutex> lk(mu);
    has_space.wait(lk, [this] { return queue.size() < kQueue; });
    queue.push_back(std::move(f));
    has_frame.notify_one();
  }
  // sends the queued frames, ends the input and waits for ffmpeg; empty on
  // success, else what went wrong
  [[nodiscard]] std::string Close() {
    {
      std::lock_guard<std::mutex> lk(mu);
      stop = true;
    }
    has_frame.notify_one();
    if (worker.joinable()) worker.join();
    std::string err = ffmpeg->Wait();
    const int werr = write_errno.load();
    if (werr != 0) {
      const std::string lost = "it stopped reading frames (" + ErrnoText(werr) + ")";
      err = err.empty() ? "ffmpeg: " + lost : err + "; " + lost;
    }
    return err;
  }
};

// the collision clips: the recent ticks and the clips being written
struct VideoRecorder::ClipState {
  struct Frame {
    OverlayState s;
    std::vector<PedestrianState> peds;  // where they were at s.t_s
  };
  struct Clip {
    std::string path, tmp_path;
    double t_begin_s = 0.0, t_end_s = 0.0;  // the window (s)
    double last_t_s = -1e300;               // the newest frame sent (s)
    ViewSmoothing view;                     // its own chase camera, from the window's start
    std::unique_ptr<Writer> writer;
  };
  std::deque<Frame> ring;  // the ticks of the last clip_before_s + event_window_s, oldest first
  std::vector<Clip> open;  // clips whose window has not ended, in encounter order
  int encounters_seen = 0;
};

std::string ClipFileName(int n, double t_s) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "collision_%d_t%.1f.mp4", n, t_s);
  return buf;
}

VideoRecorder::VideoRecorder(const WorldConfig& world, const VideoOptions& options)
    : world_(world), opt_(options) {
  namespace fs = std::filesystem;
  if (opt_.width < 16 || opt_.height < 16 || opt_.width > 7680 || opt_.height > 4320 ||
      opt_.width % 2 != 0 || opt_.height % 2 != 0) {
    throw std::invalid_argument(
        "video: size " + std::to_string(opt_.width) + "x" + std::to_string(opt_.height) +
        " not supported: width and height must be even, 16..7680 x 16..4320");
  }
  if (!(opt_.fps > 0.0 && opt_.fps <= 240.0)) {
    throw std::invalid_argument("video: fps must be in (0, 240]");
  }
  if (opt_.max_clips < 0 ||
      (opt_.max_clips > 0 && (opt_.clip_dir.empty() || !opt_.path.empty() || !opt_.stills.empty())) ||
      !(opt_.clip_before_s >= 0.0 && opt_.clip_before_s <= 60.0) ||
      !(opt_.clip_after_s >= 0.0 && opt_.clip_after_s <= 60.0)) {
    throw std::invalid_argument(
        "video: clips need max_clips >= 0, a clip folder, before/after times in [0, 60] s and a "
        "recorder of their own (no video path, no stills)");
  }
  if (opt_.view != "chase" && opt_.view != "birdseye") {
    throw std::invalid_argument("video: view \"" + opt_.view +
                                "\" unknown: expected chase or birdseye");
  }
  stills_sorted_ = opt_.stills;
  std::sort(stills_sorted_.begin(), stills_sorted_.end());
  if (opt_.still_dir.empty()) {
    opt_.still_dir =
        opt_.path.empty() ? std::string(".") : fs::path(opt_.path).parent_path().string();
    if (opt_.still_dir.empty()) opt_.still_dir = ".";
  }
  auto make_dir = [](const fs::path& d) {
    std::error_code ec;
    if (!d.empty()) fs::create_directories(d, ec);
    if (ec)
      throw std::runtime_error("video: cannot create folder " + d.string() + ": " + ec.message());
  };
  if (!stills_sorted_.empty()) make_dir(opt_.still_dir);
  if (!opt_.path.empty()) {
    make_dir(fs::path(opt_.path).parent_path());
    // written beside the final name under a hidden one (same extension for ffmpeg)
    const fs::path final_path(opt_.path);
    tmp_path_ = (final_path.parent_path() /
                 ("." + final_path.stem().string() + ".tmp" + final_path.extension().string()))
                    .string();
    {
      // fail here, not at the first frame, when the folder is not writable
      Fd probe(::open(tmp_path_.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644));
      if (probe.fd < 0)
        throw std::runtime_error("video: cannot write " + tmp_path_ + ": " + ErrnoText(errno));
    }
  }
  // no empty temporary left behind when ffmpeg is missing or does not start
  try {
    // ffmpeg encodes both; asked once, so a missing one fails here, not mid-run
    const std::string encoders = opt_.path.empty() && stills_sorted_.empty() && opt_.max_clips <= 0
                                     ? std::string()
                                     : FfmpegEncoders();
    if (!stills_sorted_.empty() && !HasEncoder(encoders, "png"))
      throw std::runtime_error("video: ffmpeg has no PNG encoder (for the stills)");

    if (!opt_.path.empty() || opt_.max_clips > 0) {
      // H.264 (libx264, tag avc1) when this ffmpeg has it, else MPEG-4 Part 2 (mp4v)
      if (HasEncoder(encoders, "libx264")) {
        codec_ = "avc1";
        encode_args_ = {"-c:v", "libx264", "-preset", "veryfast"};
      } else {
        codec_ = "mp4v";
        encode_args_ = {"-c:v", "mpeg4", "-q:v", "3"};
        warnings_.push_back(
            "video: no H.264 encoder (libx264) in ffmpeg; wrote MPEG-4 Part 2 (mp4v)");
      }
      for (const char* a : {"-pix_fmt", "yuv420p", "-movflags", "+faststart", "-f", "mp4"})
        encode_args_.emplace_back(a);
    }
    if (!opt_.path.empty()) writer_ = OpenWriter(tmp_path_);
  } catch (const std::exception&) {
    std::error_code ec;
    if (!tmp_path_.empty()) fs::remove(tmp_path_, ec);
    throw;
  }
  // the Renderer is made at the first frame, after the loop's own: the first
  // OSMesa context of the process fixes llvmpipe's thread count for all
}

VideoRecorder::~VideoRecorder() {
  // an error of the video shows only through an explicit Finish
  try {
    Finish();
  } catch (const std::exception&) {
  }
}

void VideoRecorder::CloseVideo() {
  const std::unique_ptr<Writer> w = std::move(writer_);
  const std::string err = w->Close();
  std::error_code ec;
  if (!err.empty()) {
    std::filesystem::remove(tmp_path_, ec);
    throw std::runtime_error("video: cannot write " + opt_.path + ": " + err);
  }
  MoveIntoPlace(tmp_path_, opt_.path, &ec);
  if (ec)
    warnings_.push_back("video: cannot rename " + tmp_path_ + " to " + opt_.path + ": " +
                        ec.message());
}

std::unique_ptr<VideoRecorder::Writer> VideoRecorder::OpenWriter(const std::string& path) {
  std::vector<std::string> args = encode_args_;
  args.push_back(path);
  auto w = std::make_unique<Writer>();
  w->ffmpeg = std::make_unique<FfmpegProcess>(opt_.width, opt_.height, opt_.fps, args);
  w->Start();
  return w;
}

void VideoRecorder::ClipStep(const ClosedLoop& loop, const TaskState& task, bool tick) {
  namespace fs = std::filesystem;
  if (!clip_) clip_ = std::make_unique<ClipState>();
  ClipState& c = *clip_;
  const double t = loop.Time();
  // keep this tick's state; drop what no new clip can need (an encounter
  // is known up to event_window_s after its first contact)
  if (tick) {
    c.ring.push_back({Capture(loop, task), loop.world().Pedestrians()});
    const double keep_s = opt_.clip_before_s + loop.setup().physics.event_window_s + 2.0 / opt_.fps;
    while (c.ring.size() > 1 && c.ring.front().s.t_s < t - keep_s) c.ring.pop_front();
  }
  // a clip for each encounter begun, up to max_clips
  while (c.encounters_seen < static_cast<int>(task.encounter_t_s.size())) {
    const double t0 = task.encounter_t_s[static_cast<size_t>(c.encounters_seen)];
    ++c.encounters_seen;
    if (c.encounters_seen > opt_.max_clips) continue;
    std::error_code ec;
    fs::create_directories(opt_.clip_dir, ec);
    if (ec) throw std::runtime_error("video: cannot create folder " + opt_.clip_dir + ": " + ec.message());
    ClipState::Clip clip;
    const std::string name = ClipFileName(c.encounters_seen, t0);
    clip.path = (fs::path(opt_.clip_dir) / name).string();
    clip.tmp_path = (fs::path(opt_.clip_dir) / ("." + fs::path(name).stem().string() + ".tmp.mp4")).string();
    clip.t_begin_s = t0 - opt_.clip_before_s;
    clip.t_end_s = t0 + opt_.clip_after_s;
    clip.writer = OpenWriter(clip.tmp_path);
    c.open.push_back(std::move(clip));
  }
  // each open clip: the kept frames of its window it has not had yet
  for (ClipState::Clip& clip : c.open) {
    std::swap(view_, clip.view);
    for (const ClipState::Frame& f : c.ring) {
      if (f.s.t_s <= clip.last_t_s || f.s.t_s < clip.t_begin_s - kTickEps || f.s.t_s > clip.t_end_s + kTickEps)
        continue;
      if (clip.writer->Failed()) break;
      clip.writer->Push(Compose(f.peds, f.s));
      clip.last_t_s = f.s.t_s;
    }
    std::swap(view_, clip.view);
  }
  CloseClips(false);
}

void VideoRecorder::CloseClips(bool all) {
  if (!clip_) return;
  std::vector<ClipState::Clip>& open = clip_->open;
  const double t = clip_->ring.empty() ? 0.0 : clip_->ring.back().s.t_s;
  std::string error;
  for (auto it = open.begin(); it != open.end();) {
    if (!all && t + kTickEps < it->t_end_s) {
      ++it;
      continue;
    }
    const std::string err = it->writer->Close();
    std::error_code ec;
    if (err.empty()) {
      MoveIntoPlace(it->tmp_path, it->path, &ec);
      if (ec) {
        error = "video: cannot rename " + it->tmp_path + " to " + it->path + ": " + ec.message();
      } else {
        clips_written_.push_back(it->path);
      }
    } else {
      std::filesystem::remove(it->tmp_path, ec);
      error = "video: cannot write " + it->path + ": " + err;
    }
    it = open.erase(it);
  }
  if (!error.empty()) {
    for (ClipState::Clip& c : open) {
      (void)c.writer->Close();
      std::error_code ec;
      std::filesystem::remove(c.tmp_path, ec);
    }
    open.clear();
    throw std::runtime_error(error);
  }
}

void VideoRecorder::Finish() {
  if (finished_) return;
  finished_ = true;
  for (size_t i = next_still_; i < stills_sorted_.size(); ++i) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "video: no still at %.1f s: the run ended before",
                  stills_sorted_[i]);
    warnings_.push_back(buf);
  }
  if (writer_) CloseVideo();
  CloseClips(true);
}

OverlayState VideoRecorder::Capture(const ClosedLoop& loop, const TaskState& task) {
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
  for (const auto& tp : trail_) s.trail_W.push_back(tp.second);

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
  if (last_depth_w_ > 0) {
    s.depth_width = last_depth_w_;
    s.depth_height = last_depth_h_;
    s.depth_m = last_depth_;
  } else if (loop.sensors().LastFrame().width > 0) {
    const DepthIdFrame& f = loop.sensors().LastFrame();
    s.depth_width = f.width;
    s.depth_height = f.height;
    s.depth_m = f.depth_m;
  }
  s.boxes = last_boxes_;
  s.max_depth_m = loop.sensors().Params().stereo.max_depth_m;

  s.collisions = collisions_;
  s.crashes = crashes_;
  s.since_collision_s = collisions_ > 0 ? t - last_collision_s_ : -1.0;
  s.since_crash_s = crashes_ > 0 ? t - last_crash_s_ : -1.0;
  return s;
}

ViewCamera VideoRecorder::ViewFor(const OverlayState& s) {
  const double hfov = 70.0 * kPi / 180.0;
  const Eigen::Vector2d lo = world_.bounds.min, hi = world_.bounds.max;
  if (opt_.view == "birdseye") {
    // the whole world when it fits under 20 m of height, else follow the robot
    const double vfov = 2.0 * std::atan(std::tan(0.5 * hfov) * opt_.height / opt_.width);
    const Eigen::Vector2d half = 0.5 * (hi - lo);
    const double h_fit =
        1.05 * std::max(half.x() / std::tan(0.5 * hfov), half.y() / std::tan(0.5 * vfov));
    Eigen::Vector3d centre(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.0);
    double h = h_fit;
    if (h_fit > 20.0) {
      h = 12.0;
      const double dt = view_.init ? std::max(0.0, s.t_s - view_.t_s) : 0.0;
      const double a = view_.init ? 1.0 - std::exp(-dt / 0.5) : 1.0;
      view_.focus_W += a * (Eigen::Vector3d(s.p_WB.x(), s.p_WB.y(), 0.0) - view_.focus_W);
      view_.init = true;
      view_.t_s = s.t_s;
      centre = view_.focus_W;
    }
    return LookAtCamera(centre + Eigen::Vector3d(0.0, 0.0, h), centre, Eigen::Vector3d::UnitY(),
                        opt_.width, opt_.height, hfov);
  }
  // chase: behind the robot along its (smoothed) body yaw, high above, looking down at it
  const double dt = view_.init ? std::max(0.0, s.t_s - view_.t_s) : 0.0;
  if (!view_.init) {
    view_.focus_W = s.p_WB;
    view_.yaw_rad = s.body_yaw_rad;
  } else {
    const double a_p = 1.0 - std::exp(-dt / 0.4);
    const double a_y = 1.0 - std::exp(-dt / 1.5);
    view_.focus_W += a_p * (s.p_WB - view_.focus_W);
    view_.yaw_rad = WrapPi(view_.yaw_rad + a_y * WrapPi(s.body_yaw_rad - view_.yaw_rad));
  }
  view_.init = true;
  view_.t_s = s.t_s;
  const Eigen::Vector3d fwd(std::cos(view_.yaw_rad), std::sin(view_.yaw_rad), 0.0);
  const Eigen::Vector3d target = view_.focus_W + 1.2 * fwd - Eigen::Vector3d(0.0, 0.0, 0.5);
  const Eigen::Vector3d eye = view_.focus_W - 3.2 * fwd + Eigen::Vector3d(0.0, 0.0, 6.5);
  return LookAtCamera(eye, target, Eigen::Vector3d::UnitZ(), opt_.width, opt_.height, hfov);
}

cv::Mat VideoRecorder::Compose(const ClosedLoop& loop, const OverlayState& s) {
  return Compose(loop.world().Pedestrians(), s);
}

cv::Mat VideoRecorder::Compose(const std::vector<PedestrianState>& peds, const OverlayState& s) {
  const ViewCamera view = ViewFor(s);
  if (!renderer_)
    renderer_ = std::make_unique<Renderer>(world_, opt_.width, opt_.height, -1, 0.1, 300.0);
  renderer_->SetPedestrians(peds);
  renderer_->RenderColor(view.T_WC, view.K, &rgb_);
  cv::Mat frame;
  cv::cvtColor(cv::Mat(opt_.height, opt_.width, CV_8UC3, rgb_.data()), frame, cv::COLOR_RGB2BGR);
  DrawFrameOverlays(s, view, &frame);
  return frame;
}

void VideoRecorder::OnStep(const ClosedLoop& loop, const TaskState& task) {
  if (finished_) return;
  const double t = loop.Time();
  const std::int64_t k = loop.StepIndex();
  if (!ticking_) {
    frame_tick_ = Ticker(opt_.fps, loop.setup().rates.physics_hz, "video fps");
    trail_tick_ = Ticker(kTrailHz, loop.setup().rates.physics_hz, "video trail");
    ticking_ = true;
  }

  // per-step bookkeeping: events, newest depth image and boxes
  if (task.collision_now) {
    ++collisions_;
    last_collision_s_ = t;
  }
  if (task.crash_now) {
    ++crashes_;
    last_crash_s_ = t;
    trail_.clear();  // the robot was put back: no line across the jump
  }
  const SensorOutbox& out = loop.StepMessages();
  if (!out.depth_images.empty()) {
    const core::DepthImage& d = out.depth_images.back();
    last_depth_ = d.depth_m;
    last_depth_w_ = d.K.width;
    last_depth_h_ = d.K.height;
  }
  if (!out.detections.empty()) last_boxes_ = out.detections.back().boxes;
  if (trail_.empty() || trail_tick_.At(k)) {
    trail_.emplace_back(t, loop.world().Quad().p_WB);
    while (trail_.front().first < t - kTrailS) trail_.pop_front();
  }

  const bool on_tick = frame_tick_.Poll(k);
  if (opt_.max_clips > 0) {
    // clips only: the whole video and stills are other recorders' work
    ClipStep(loop, task, on_tick);
    return;
  }
  const bool tick = writer_ && on_tick;
  const bool still =
      next_still_ < stills_sorted_.size() && t + kTickEps >= stills_sorted_[next_still_];
  if (!tick && !still) return;

  const OverlayState s = Capture(loop, task);
  const cv::Mat frame = Compose(loop, s);
  if (tick) {
    if (writer_->Failed()) {
      finished_ = true;
      CloseVideo();  // throws with ffmpeg's own message
    }
    writer_->Push(frame);
    ++frames_;
  }
  while (next_still_ < stills_sorted_.size() && t + kTickEps >= stills_sorted_[next_still_]) {
    const std::string path =
        (std::filesystem::path(opt_.still_dir) / StillFileName(stills_sorted_[next_still_]))
            .string();
    const std::string tmp = path + ".tmp.png";
    std::error_code ec;
    try {
      WritePng(frame, tmp);
    } catch (const std::exception&) {
      std::filesystem::remove(tmp, ec);
      throw;
    }
    MoveIntoPlace(tmp, path, &ec);
    if (ec)
      throw std::runtime_error("video: cannot rename " + tmp + " to " + path + ": " + ec.message());
    stills_written_.push_back(path);
    ++next_still_;
  }
}

}  // namespace asaa::sim
