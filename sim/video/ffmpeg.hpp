#pragma once
// The ffmpeg program as the videos' encoder: a child process reading raw BGR
// frames on its stdin (MP4 videos and clips, PNG stills), started through
// sim/io/process.hpp. Its errors are ours: a missing ffmpeg names
// tools/bootstrap, a failed encode ends with the tail of ffmpeg's stderr.

#include <cstddef>
#include <string>
#include <vector>

#include <sys/types.h>

#include <opencv2/core.hpp>

namespace asaa::sim {

/// A file descriptor closed when it goes out of scope.
struct Fd {
  int fd = -1;
  Fd() = default;
  explicit Fd(int f) : fd(f) {}
  Fd(const Fd&) = delete;
  Fd& operator=(const Fd&) = delete;
  ~Fd() { Close(); }
  void Close();
};

/// std::strerror's text for an errno.
std::string ErrnoText(int err);

/// ffmpeg reading raw BGR frames of w x h at fps from its stdin, then the
/// output options in `out_args`; its stderr goes to an unlinked temporary
/// file, read back when it fails. Throws std::runtime_error naming
/// tools/bootstrap when ffmpeg is not on PATH.
class FfmpegProcess {
 public:
  FfmpegProcess(int w, int h, double fps, const std::vector<std::string>& out_args);
  FfmpegProcess(const FfmpegProcess&) = delete;
  FfmpegProcess& operator=(const FfmpegProcess&) = delete;
  ~FfmpegProcess();

  /// Sends one frame (CV_8UC3 of the size given); 0 or the errno of the
  /// failed write (EPIPE: ffmpeg has stopped).
  [[nodiscard]] int Write(const cv::Mat& bgr);
  /// Closes ffmpeg's stdin and waits for it; empty when it exited with 0,
  /// else what happened and the end of its stderr.
  [[nodiscard]] std::string Wait();

 private:
  // ": <last lines of ffmpeg's stderr>", or "" when it wrote none
  [[nodiscard]] std::string StderrTail() const;

  pid_t pid_ = -1;
  Fd in_;   // write end of ffmpeg's stdin
  Fd err_;  // ffmpeg's stderr (unlinked file)
  size_t frame_bytes_ = 0;
};

/// The encoders of this ffmpeg, as `ffmpeg -encoders` lists them.
std::string FfmpegEncoders();
/// Whether the list of FfmpegEncoders() has the encoder `name`.
bool HasEncoder(const std::string& list, const std::string& name);
/// Writes bgr (CV_8UC3) as a PNG file at path with ffmpeg's PNG encoder.
void WritePng(const cv::Mat& bgr, const std::string& path);

}  // namespace asaa::sim
