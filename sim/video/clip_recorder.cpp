#include "sim/video/clip_recorder.hpp"

#include <filesystem>
#include <stdexcept>
#include <utility>

#include "sim/io/file.hpp"
#include "sim/loop.hpp"

namespace asaa::sim {

ClipRecorder::ClipRecorder(const VideoOptions& options, std::vector<std::string> encode_args)
    : opt_(options), encode_args_(std::move(encode_args)) {}

void ClipRecorder::Step(const ClosedLoop& loop, const TaskState& task, bool tick, const OverlayHistory& history,
                        const ComposeFn& compose) {
  const double t = loop.Time();
  // keep this tick's state; drop what no new clip can need (an encounter
  // is known up to event_window_s after its first contact)
  if (tick) {
    ring_.push_back({CaptureOverlay(loop, task, history), loop.world().Pedestrians()});
    const double keep_s = opt_.clip_before_s + loop.setup().physics.event_window_s + 2.0 / opt_.fps;
    while (ring_.size() > 1 && ring_.front().s.t_s < t - keep_s) ring_.pop_front();
  }
  StartClips(task);
  RenderOpen(compose);
  Close(false);
}

void ClipRecorder::StartClips(const TaskState& task) {
  namespace fs = std::filesystem;
  while (encounters_seen_ < static_cast<int>(task.encounter_t_s.size())) {
    const double t0 = task.encounter_t_s[static_cast<size_t>(encounters_seen_)];
    ++encounters_seen_;
    if (encounters_seen_ > opt_.max_clips) continue;
    std::error_code ec;
    fs::create_directories(opt_.clip_dir, ec);
    if (ec) throw std::runtime_error("video: cannot create folder " + opt_.clip_dir + ": " + ec.message());
    Clip clip;
    const std::string name = ClipFileName(encounters_seen_, t0);
    clip.path = (fs::path(opt_.clip_dir) / name).string();
    clip.tmp_path = (fs::path(opt_.clip_dir) / ("." + fs::path(name).stem().string() + ".tmp.mp4")).string();
    clip.t_begin_s = t0 - opt_.clip_before_s;
    clip.t_end_s = t0 + opt_.clip_after_s;
    std::vector<std::string> args = encode_args_;
    args.push_back(clip.tmp_path);
    clip.writer = std::make_unique<FrameWriter>(opt_.width, opt_.height, opt_.fps, args);
    open_.push_back(std::move(clip));
  }
}

void ClipRecorder::RenderOpen(const ComposeFn& compose) {
  for (Clip& clip : open_) {
    for (const ClipFrame& f : ring_) {
      if (f.s.t_s <= clip.last_t_s || f.s.t_s < clip.t_begin_s - kVideoTickEps ||
          f.s.t_s > clip.t_end_s + kVideoTickEps)
        continue;
      if (clip.writer->Failed()) break;
      clip.writer->Push(compose(f, &clip.view));
      clip.last_t_s = f.s.t_s;
    }
  }
}

void ClipRecorder::Close(bool all) {
  const double t = ring_.empty() ? 0.0 : ring_.back().s.t_s;
  std::string error;
  for (auto it = open_.begin(); it != open_.end();) {
    if (!all && t + kVideoTickEps < it->t_end_s) {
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
        written_.push_back(it->path);
      }
    } else {
      std::filesystem::remove(it->tmp_path, ec);
      error = "video: cannot write " + it->path + ": " + err;
    }
    it = open_.erase(it);
  }
  if (!error.empty()) {
    for (Clip& c : open_) {
      (void)c.writer->Close();
      std::error_code ec;
      std::filesystem::remove(c.tmp_path, ec);
    }
    open_.clear();
    throw std::runtime_error(error);
  }
}

}  // namespace asaa::sim
