#pragma once
// The writer of one video file: frames fed to an ffmpeg process
// (sim/video/ffmpeg.hpp) on a worker thread, in order, at most kQueue frames
// behind the caller, so rendering and encoding overlap.

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <deque>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include <opencv2/core.hpp>

#include "sim/video/ffmpeg.hpp"

namespace asaa::sim {

class FrameWriter {
 public:
  static constexpr size_t kQueue = 4;  // frames queued at most

  /// Starts ffmpeg on frames of width x height (px) at fps (Hz) with the
  /// output options out_args (ending with the file), and the worker; throws
  /// as FfmpegProcess does. Close must be called before destruction.
  FrameWriter(int width, int height, double fps, const std::vector<std::string>& out_args);
  FrameWriter(const FrameWriter&) = delete;
  FrameWriter& operator=(const FrameWriter&) = delete;

  /// True once a write failed (ffmpeg stopped reading); later frames are dropped.
  [[nodiscard]] bool Failed() const { return write_errno_.load() != 0; }
  /// Queues a BGR frame (CV_8UC3, width x height), waiting while the queue is full.
  void Push(cv::Mat frame);
  /// Sends the queued frames, ends the input and waits for ffmpeg; empty on
  /// success, else what went wrong.
  [[nodiscard]] std::string Close();

 private:
  void Run();

  std::unique_ptr<FfmpegProcess> ffmpeg_;
  std::thread worker_;
  std::mutex mu_;
  std::condition_variable has_frame_, has_space_;
  std::deque<cv::Mat> queue_;
  bool stop_ = false;
  std::atomic<int> write_errno_{0};  // of the first failed write
};

}  // namespace asaa::sim
