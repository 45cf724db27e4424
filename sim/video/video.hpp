#pragma once
// Off-screen episode videos (results/README.md "What a run writes"): a chase or bird's-eye
// view of the world rendered with its own OSMesa Renderer, overlays in the
// style of the paper's figures (FOV wedge, trail, primitives, goal, tracks
// with 2-sigma ellipses, SUD ring), a depth inset with the detector's boxes
// and a status line; H.264 MP4 at 30 frames per second of sim time, PNG
// stills on request, both encoded by the ffmpeg program (frames piped to
// it, sim/video/ffmpeg.hpp, on a worker thread, sim/video/frame_writer.hpp).
// Collision clips (max_clips > 0, sim/video/clip_recorder.hpp): the overlay
// state of the last clip_before_s kept in a ring buffer at the frame rate and
// rendered only for the window of each collision encounter, clip_before_s
// before its first contact to clip_after_s after it. The overlay state comes
// from sim/video/overlay_capture.hpp. The recorder only reads the loop's
// state: recording changes no metric.

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <opencv2/core.hpp>

#include "core/units.hpp"
#include "core/messages.hpp"
#include "sim/meters/task_state.hpp"
#include "sim/config/world_config.hpp"
#include "sim/physics/world_state.hpp"
#include "sim/schedule.hpp"
#include "sim/video/overlay.hpp"
#include "sim/video/overlay_capture.hpp"

namespace asaa::sim {

class ClipRecorder;
class ClosedLoop;
class FrameWriter;
class Renderer;

/// Slack on the clip and still times (s).
constexpr double kVideoTickEps = 1e-6;

struct VideoOptions {
  int width = 1280;            // frame width (px)
  int height = 720;            // frame height (px)
  double fps = 30.0;           // frames per second of sim time (Hz)
  std::string path;            // MP4 file; empty: no video, stills only
  std::vector<double> stills;  // sim times of PNG stills (s)
  std::string still_dir;       // folder of the stills; empty: the folder of `path`
  std::string view = "chase";  // "chase" (behind and above the robot) or "birdseye" (top-down)
  int max_clips = 0;           // > 0: a clip of each of the first max_clips collision encounters
  std::string clip_dir;        // folder of the clips (created when the first is written)
  double clip_before_s = 3.0;  // a clip starts this long before the encounter's first contact (s)
  double clip_after_s = 1.0;   // and ends this long after it (s)
};

/// Parses "WxH" (e.g. "1280x720") into options->width, height; throws
/// std::invalid_argument naming the expected form.
void ParseVideoSize(const std::string& wxh, VideoOptions* options);

/// File name of the still at sim time t: "still_<t with 1 decimal>.png".
std::string StillFileName(double t_s);

/// File name of the clip of collision encounter n (1-based, the row of
/// collisions.csv) begun at sim time t: "collision_<n>_t<t with 1 decimal>.mp4".
std::string ClipFileName(int n, double t_s);

/// The smoothed state of a main view camera: the video's, or one clip's.
struct ViewSmoothing {
  bool init = false;
  double t_s = 0.0;                                   // of the last update (s)
  Eigen::Vector3d focus_W = Eigen::Vector3d::Zero();  // point followed (m)
  double yaw_rad = 0.0;                               // chase: the smoothed body yaw (rad)
};

class VideoRecorder {
 public:
  /// Starts ffmpeg on the video file (when options.path is set). Throws
  /// std::invalid_argument on bad options, std::runtime_error when the file
  /// cannot be written or ffmpeg is not on PATH.
  VideoRecorder(const WorldConfig& world, const VideoOptions& options);
  ~VideoRecorder();
  VideoRecorder(const VideoRecorder&) = delete;
  VideoRecorder& operator=(const VideoRecorder&) = delete;

  /// Called after every physics step (EpisodeOptions::observer). Renders a
  /// frame when sim time passes the next 1/fps tick or a still's time; with
  /// clips, keeps the tick's state and renders the windows of the encounters
  /// begun (TaskState::encounter_t_s).
  /// Throws std::runtime_error when ffmpeg fails (with the end of its stderr).
  void OnStep(const ClosedLoop& loop, const TaskState& task);
  /// Closes the file (written as a hidden temporary, renamed to `path`
  /// here); further OnStep calls are ignored. Throws std::runtime_error when
  /// ffmpeg did not exit cleanly (the temporary is removed).
  void Finish();

  [[nodiscard]] int FramesWritten() const { return frames_; }
  [[nodiscard]] const std::vector<std::string>& StillsWritten() const { return stills_written_; }
  /// Paths of the collision clips finished so far, in encounter order.
  [[nodiscard]] const std::vector<std::string>& ClipsWritten() const;
  /// The codec tag in use: "avc1" (H.264) or "mp4v" (MPEG-4 Part 2, when
  /// ffmpeg has no libx264); empty without a video file.
  [[nodiscard]] const std::string& Codec() const { return codec_; }
  /// Warnings (e.g. the H.264 fallback), for metrics.json.
  [[nodiscard]] const std::vector<std::string>& Warnings() const { return warnings_; }

  /// The state the overlays draw, from the loop (exposed for tests).
  OverlayState Capture(const ClosedLoop& loop, const TaskState& task);
  /// The main view camera for the robot state in `s` (smoothed over calls).
  ViewCamera ViewFor(const OverlayState& s);
  /// Renders the world and the overlays into a BGR frame.
  cv::Mat Compose(const ClosedLoop& loop, const OverlayState& s);
  /// The same with the pedestrians where they were at s.t_s.
  cv::Mat Compose(const std::vector<PedestrianState>& peds, const OverlayState& s);

 private:
  // the main view camera for s, smoothed in *view
  ViewCamera ViewFor(const OverlayState& s, ViewSmoothing* view);
  // the frame of s with the pedestrians peds, seen through *view
  cv::Mat Compose(const std::vector<PedestrianState>& peds, const OverlayState& s, ViewSmoothing* view);
  // ends ffmpeg and renames the file; throws on its failure
  void CloseVideo();
  // writes the stills due at sim time t from frame
  void WriteStills(double t, const cv::Mat& frame);
  WorldConfig world_;
  VideoOptions opt_;
  std::unique_ptr<Renderer> renderer_;
  std::unique_ptr<FrameWriter> writer_;
  std::string codec_;
  std::string tmp_path_;  // the file being written, renamed to opt_.path by Finish
  std::vector<std::string> warnings_;
  // frames at fps and trail points at 30 Hz, on the loop's schedule (set at the first step)
  bool ticking_ = false;
  Ticker frame_tick_, trail_tick_;
  size_t next_still_ = 0;       // index into the sorted stills
  std::vector<double> stills_sorted_;
  std::vector<std::string> stills_written_;
  std::vector<std::string> encode_args_;  // ffmpeg output options before the file name
  std::unique_ptr<ClipRecorder> clips_;   // with max_clips > 0
  int frames_ = 0;
  bool finished_ = false;
  OverlayHistory history_;  // task state kept between calls
  ViewSmoothing view_;      // smoothed chase camera
  std::vector<uint8_t> rgb_;
};

}  // namespace asaa::sim
