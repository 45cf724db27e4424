#include "sim/video/video.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>
#include <utility>

#include <opencv2/imgproc.hpp>

#include "core/units.hpp"
#include "sim/io/file.hpp"
#include "sim/loop.hpp"
#include "sim/render/renderer.hpp"
#include "sim/video/clip_recorder.hpp"
#include "sim/video/ffmpeg.hpp"
#include "sim/video/frame_writer.hpp"

#include <fcntl.h>

namespace asaa::sim {
namespace {

using ::asaa::core::kPi;
using ::asaa::core::WrapPi;
constexpr double kTrailHz = 30.0;  // trail points (Hz)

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
    if (!opt_.path.empty()) {
      std::vector<std::string> args = encode_args_;
      args.push_back(tmp_path_);
      writer_ = std::make_unique<FrameWriter>(opt_.width, opt_.height, opt_.fps, args);
    }
    if (opt_.max_clips > 0) clips_ = std::make_unique<ClipRecorder>(opt_, encode_args_);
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
  const std::unique_ptr<FrameWriter> w = std::move(writer_);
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

const std::vector<std::string>& VideoRecorder::ClipsWritten() const {
  static const std::vector<std::string> kNone;
  return clips_ ? clips_->Written() : kNone;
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
  if (clips_) clips_->Close(true);
}

OverlayState VideoRecorder::Capture(const ClosedLoop& loop, const TaskState& task) {
  return CaptureOverlay(loop, task, history_);
}

ViewCamera VideoRecorder::ViewFor(const OverlayState& s) { return ViewFor(s, &view_); }

ViewCamera VideoRecorder::ViewFor(const OverlayState& s, ViewSmoothing* view) {
  const double hfov = core::DegToRad(70.0);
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
      const double dt = view->init ? std::max(0.0, s.t_s - view->t_s) : 0.0;
      const double a = view->init ? 1.0 - std::exp(-dt / 0.5) : 1.0;
      view->focus_W += a * (Eigen::Vector3d(s.p_WB.x(), s.p_WB.y(), 0.0) - view->focus_W);
      view->init = true;
      view->t_s = s.t_s;
      centre = view->focus_W;
    }
    return LookAtCamera(centre + Eigen::Vector3d(0.0, 0.0, h), centre, Eigen::Vector3d::UnitY(),
                        opt_.width, opt_.height, hfov);
  }
  // chase: behind the robot along its (smoothed) body yaw, high above, looking down at it
  const double dt = view->init ? std::max(0.0, s.t_s - view->t_s) : 0.0;
  if (!view->init) {
    view->focus_W = s.p_WB;
    view->yaw_rad = s.body_yaw_rad;
  } else {
    const double a_p = 1.0 - std::exp(-dt / 0.4);
    const double a_y = 1.0 - std::exp(-dt / 1.5);
    view->focus_W += a_p * (s.p_WB - view->focus_W);
    view->yaw_rad = WrapPi(view->yaw_rad + a_y * WrapPi(s.body_yaw_rad - view->yaw_rad));
  }
  view->init = true;
  view->t_s = s.t_s;
  const Eigen::Vector3d fwd(std::cos(view->yaw_rad), std::sin(view->yaw_rad), 0.0);
  const Eigen::Vector3d target = view->focus_W + 1.2 * fwd - Eigen::Vector3d(0.0, 0.0, 0.5);
  const Eigen::Vector3d eye = view->focus_W - 3.2 * fwd + Eigen::Vector3d(0.0, 0.0, 6.5);
  return LookAtCamera(eye, target, Eigen::Vector3d::UnitZ(), opt_.width, opt_.height, hfov);
}

cv::Mat VideoRecorder::Compose(const ClosedLoop& loop, const OverlayState& s) {
  return Compose(loop.world().Pedestrians(), s, &view_);
}

cv::Mat VideoRecorder::Compose(const std::vector<PedestrianState>& peds, const OverlayState& s) {
  return Compose(peds, s, &view_);
}

cv::Mat VideoRecorder::Compose(const std::vector<PedestrianState>& peds, const OverlayState& s,
                               ViewSmoothing* smoothing) {
  const ViewCamera view = ViewFor(s, smoothing);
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

  // per-step bookkeeping: events, newest depth image and boxes, trail
  history_.Update(loop, task, trail_tick_.At(k));

  const bool on_tick = frame_tick_.Poll(k);
  if (opt_.max_clips > 0) {
    // clips only: the whole video and stills are other recorders' work
    clips_->Step(loop, task, on_tick, history_, [this](const ClipFrame& f, ViewSmoothing* view) {
      return Compose(f.peds, f.s, view);
    });
    return;
  }
  const bool tick = writer_ && on_tick;
  const bool still =
      next_still_ < stills_sorted_.size() && t + kVideoTickEps >= stills_sorted_[next_still_];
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
  WriteStills(t, frame);
}

void VideoRecorder::WriteStills(double t, const cv::Mat& frame) {
  while (next_still_ < stills_sorted_.size() && t + kVideoTickEps >= stills_sorted_[next_still_]) {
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
