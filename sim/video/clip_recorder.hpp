#pragma once
// Collision clips (VideoOptions::max_clips): the overlay state of every
// frame tick of the last clip_before_s (plus the event window, in which an
// encounter becomes known) kept in a ring buffer with the pedestrians, and a
// clip of each of the first max_clips collision encounters rendered from it,
// clip_before_s before the encounter's first contact to clip_after_s after
// it, each with its own smoothed view and its own file.

#include <deque>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/meters/task_state.hpp"
#include "sim/physics/world_state.hpp"
#include "sim/video/frame_writer.hpp"
#include "sim/video/overlay.hpp"
#include "sim/video/overlay_capture.hpp"
#include "sim/video/video.hpp"

namespace asaa::sim {

class ClosedLoop;

/// One kept tick: the overlay state and the pedestrians at its time.
struct ClipFrame {
  OverlayState s;
  std::vector<PedestrianState> peds;  // where they were at s.t_s
};

class ClipRecorder {
 public:
  /// Renders a kept tick seen through a clip's smoothed view.
  using ComposeFn = std::function<cv::Mat(const ClipFrame& frame, ViewSmoothing* view)>;

  /// Clips of options (max_clips > 0, clip_dir, clip_before_s, clip_after_s,
  /// size and fps) encoded with the ffmpeg output options encode_args.
  ClipRecorder(const VideoOptions& options, std::vector<std::string> encode_args);
  ClipRecorder(const ClipRecorder&) = delete;
  ClipRecorder& operator=(const ClipRecorder&) = delete;

  /// After a physics step: keeps this tick's state (when tick), starts the
  /// clips of the encounters begun, renders the frames of the open ones and
  /// closes those that are done. Throws std::runtime_error when a clip
  /// cannot be written (every open clip is then dropped).
  void Step(const ClosedLoop& loop, const TaskState& task, bool tick, const OverlayHistory& history,
            const ComposeFn& compose);
  /// Closes the clips whose window has ended, or all (at the end of the run); throws as Step.
  void Close(bool all);
  /// Paths of the clips finished so far, in encounter order.
  [[nodiscard]] const std::vector<std::string>& Written() const { return written_; }

 private:
  struct Clip {
    std::string path, tmp_path;
    double t_begin_s = 0.0, t_end_s = 0.0;  // the window (s)
    double last_t_s = -1e300;               // the newest frame sent (s)
    ViewSmoothing view;                     // its own chase camera, from the window's start
    std::unique_ptr<FrameWriter> writer;
  };
  // a clip for each encounter begun, up to max_clips
  void StartClips(const TaskState& task);
  // each open clip: the kept frames of its window it has not had yet
  void RenderOpen(const ComposeFn& compose);

  VideoOptions opt_;
  std::vector<std::string> encode_args_;  // ffmpeg output options before the file name
  std::deque<ClipFrame> ring_;  // the ticks of the last clip_before_s + event_window_s, oldest first
  std::vector<Clip> open_;      // clips whose window has not ended, in encounter order
  int encounters_seen_ = 0;
  std::vector<std::string> written_;
};

}  // namespace asaa::sim
