#include "sim/video/frame_writer.hpp"

#include <utility>

namespace asaa::sim {

FrameWriter::FrameWriter(int width, int height, double fps, const std::vector<std::string>& out_args)
    : ffmpeg_(std::make_unique<FfmpegProcess>(width, height, fps, out_args)) {
  worker_ = std::thread([this] { Run(); });
}

// the worker: frames in order to ffmpeg until stopped and drained
void FrameWriter::Run() {
  for (;;) {
    cv::Mat f;
    {
      std::unique_lock<std::mutex> lk(mu_);
      has_frame_.wait(lk, [this] { return stop_ || !queue_.empty(); });
      if (queue_.empty()) return;
      f = std::move(queue_.front());
      queue_.pop_front();
    }
    has_space_.notify_one();
    if (write_errno_.load() != 0) continue;
    const int err = ffmpeg_->Write(f);
    if (err != 0) write_errno_.store(err);
  }
}

void FrameWriter::Push(cv::Mat frame) {
  std::unique_lock<std::mutex> lk(mu_);
  has_space_.wait(lk, [this] { return queue_.size() < kQueue; });
  queue_.push_back(std::move(frame));
  has_frame_.notify_one();
}

std::string FrameWriter::Close() {
  {
    std::lock_guard<std::mutex> lk(mu_);
    stop_ = true;
  }
  has_frame_.notify_one();
  if (worker_.joinable()) worker_.join();
  std::string err = ffmpeg_->Wait();
  const int werr = write_errno_.load();
  if (werr != 0) {
    const std::string lost = "it stopped reading frames (" + ErrnoText(werr) + ")";
    err = err.empty() ? "ffmpeg: " + lost : err + "; " + lost;
  }
  return err;
}

}  // namespace asaa::sim
