#include "sim/video/ffmpeg.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim/io/process.hpp"

namespace asaa::sim {

void Fd::Close() {
  if (fd >= 0) ::close(fd);
  fd = -1;
}

std::string ErrnoText(int err) { return std::strerror(err); }

namespace {

// why ffmpeg could not be started (the errno of its exec)
std::runtime_error FfmpegStartError(int err) {
  if (err == ENOENT) {
    return std::runtime_error(
        "video: the ffmpeg program is not on PATH (it encodes the MP4 videos and PNG stills); "
        "install it with tools/bootstrap (Debian package ffmpeg)");
  }
  return std::runtime_error("video: cannot start ffmpeg: " + ErrnoText(err));
}

// starts `ffmpeg args...` with the given stdin, stdout and stderr (-1:
// /dev/null); the child's pid. Throws std::runtime_error naming
// tools/bootstrap when ffmpeg is not on PATH.
pid_t SpawnFfmpeg(const std::vector<std::string>& args, int in_fd, int out_fd, int err_fd) {
  std::vector<std::string> argv = {"ffmpeg"};
  argv.insert(argv.end(), args.begin(), args.end());
  ChildOptions o;
  o.stdin_fd = in_fd >= 0 ? in_fd : kChildDevNull;
  o.stdout_fd = out_fd >= 0 ? out_fd : kChildDevNull;
  o.stderr_fd = err_fd >= 0 ? err_fd : kChildDevNull;
  const Child child = StartChild(argv, o);
  if (child.exec_errno != 0) {
    (void)WaitChild(child.pid);
    throw FfmpegStartError(child.exec_errno);
  }
  return child.pid;
}

std::string DescribeStatus(int status) {
  if (status < 0) return "could not be waited for";
  if (WIFEXITED(status)) return "exited with status " + std::to_string(WEXITSTATUS(status));
  if (WIFSIGNALED(status)) return "was killed by signal " + std::to_string(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

// writes all n bytes to fd with SIGPIPE blocked in this thread, so a reader
// that died gives EPIPE rather than ending the process; 0 or the errno
int WriteAll(int fd, const uint8_t* data, size_t n) {
  sigset_t pipe_set, old;
  sigemptyset(&pipe_set);
  sigaddset(&pipe_set, SIGPIPE);
  pthread_sigmask(SIG_BLOCK, &pipe_set, &old);
  int err = 0;
  while (n > 0) {
    const ssize_t k = ::write(fd, data, n);
    if (k < 0) {
      if (errno == EINTR) continue;
      err = errno;
      break;
    }
    data += k;
    n -= static_cast<size_t>(k);
  }
  if (err == EPIPE && !sigismember(&old, SIGPIPE)) {
    // take the SIGPIPE now pending on this thread before unblocking it
    const timespec zero{0, 0};
    while (sigtimedwait(&pipe_set, nullptr, &zero) > 0) {
    }
  }
  pthread_sigmask(SIG_SETMASK, &old, nullptr);
  return err;
}

}  // namespace

FfmpegProcess::FfmpegProcess(int w, int h, double fps, const std::vector<std::string>& out_args) {
  // stderr file
  std::string name = (std::filesystem::temp_directory_path() / "asaa_ffmpeg_XXXXXX").string();
  err_.fd = ::mkostemp(name.data(), O_CLOEXEC);
  if (err_.fd < 0)
    throw std::runtime_error("video: cannot create a temporary file " + name + ": " + ErrnoText(errno));
  ::unlink(name.c_str());
  // stdin pipe and the command
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0)
    throw std::runtime_error("video: cannot make a pipe: " + ErrnoText(errno));
  Fd rd(fds[0]);
  in_.fd = fds[1];
  char size[32], rate[32];
  std::snprintf(size, sizeof(size), "%dx%d", w, h);
  std::snprintf(rate, sizeof(rate), "%.9g", fps);
  std::vector<std::string> args = {
      "-nostdin", "-hide_banner", "-nostats", "-loglevel", "error", "-y",  // quiet, overwrite
      "-f", "rawvideo", "-pix_fmt", "bgr24", "-video_size", size,         // raw frames
      "-framerate", rate, "-i", "-"};                                     // on stdin
  args.insert(args.end(), out_args.begin(), out_args.end());
  pid_ = SpawnFfmpeg(args, rd.fd, -1, err_.fd);
  frame_bytes_ = static_cast<size_t>(w) * static_cast<size_t>(h) * 3;
}

FfmpegProcess::~FfmpegProcess() {
  if (pid_ > 0) (void)Wait();
}

int FfmpegProcess::Write(const cv::Mat& bgr) {
  if (bgr.type() != CV_8UC3 || bgr.total() * 3 != frame_bytes_)
    throw std::logic_error("video: frame of the wrong type or size for ffmpeg");
  const cv::Mat c = bgr.isContinuous() ? bgr : bgr.clone();
  return WriteAll(in_.fd, c.data, frame_bytes_);
}

std::string FfmpegProcess::Wait() {
  in_.Close();
  const int status = WaitChild(pid_);
  pid_ = -1;
  if (status >= 0 && WIFEXITED(status) && WEXITSTATUS(status) == 0) return {};
  return "ffmpeg " + DescribeStatus(status) + StderrTail();
}

std::string FfmpegProcess::StderrTail() const {
  struct stat st {};
  if (::fstat(err_.fd, &st) != 0 || st.st_size <= 0) return {};
  constexpr off_t kTail = 1000;  // bytes
  const off_t from = std::max<off_t>(0, st.st_size - kTail);
  std::string text(static_cast<size_t>(st.st_size - from), '\0');
  const ssize_t k = ::pread(err_.fd, text.data(), text.size(), from);
  if (k <= 0) return {};
  text.resize(static_cast<size_t>(k));
  if (from > 0) text = "..." + text.substr(std::min(text.size(), text.find('\n') + 1));
  while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
  for (char& c : text) {
    if (c == '\n') c = ' ';
  }
  return text.empty() ? std::string() : ": " + text;
}

std::string FfmpegEncoders() {
  const Captured c = RunCapture({"ffmpeg", "-hide_banner", "-loglevel", "error", "-encoders"}, false);
  if (c.exec_errno != 0) throw FfmpegStartError(c.exec_errno);
  return c.output;
}

bool HasEncoder(const std::string& list, const std::string& name) {
  return list.find(" " + name + " ") != std::string::npos;
}

void WritePng(const cv::Mat& bgr, const std::string& path) {
  FfmpegProcess ff(bgr.cols, bgr.rows, 1.0,
                   {"-frames:v", "1", "-c:v", "png", "-f", "image2", "-update", "1", path});
  const int werr = ff.Write(bgr);
  std::string err = ff.Wait();
  if (err.empty() && werr != 0) err = ErrnoText(werr);
  if (!err.empty()) throw std::runtime_error("video: cannot write " + path + ": " + err);
}


}  // namespace asaa::sim
