#include "sim/io/process.hpp"

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <stdexcept>

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

namespace asaa::sim {
namespace {

// argv[0] as execv wants it: a name with a '/' as it is, else the first
// executable file of that name on PATH (the bare name when there is none,
// so that the exec fails with ENOENT)
std::string ResolveProgram(const std::string& name) {
  if (name.find('/') != std::string::npos) return name;
  const char* path = std::getenv("PATH");
  const std::string dirs = path != nullptr ? path : "/usr/local/bin:/usr/bin:/bin";
  std::size_t start = 0;
  while (start <= dirs.size()) {
    const std::size_t end = std::min(dirs.find(':', start), dirs.size());
    const std::string dir = end > start ? dirs.substr(start, end - start) : ".";
    const std::string candidate = dir + "/" + name;
    if (::access(candidate.c_str(), X_OK) == 0) return candidate;
    start = end + 1;
  }
  return name;
}

// writes all of text to fd from the child (async-signal-safe)
void WriteFromChild(int fd, const char* text, std::size_t n) {
  while (n > 0) {
    const ssize_t k = ::write(fd, text, n);
    if (k <= 0) return;
    text += k;
    n -= static_cast<std::size_t>(k);
  }
}

// the child's side, between fork and exec: only async-signal-safe calls
[[noreturn]] void ExecChild(const char* program, char* const* argv, const ChildOptions& o,
                            int devnull_fd, pid_t parent, int status_fd) {
  if (o.own_process_group) ::setpgid(0, 0);
  if (o.die_with_parent) {
    ::prctl(PR_SET_PDEATHSIG, SIGKILL);
    if (::getppid() != parent) ::_exit(127);  // the parent died before the prctl
  }
  // standard streams (dup2 clears close-on-exec on 0..2)
  const int io[3] = {o.stdin_fd, o.stdout_fd, o.stderr_fd};
  for (int target = 0; target < 3; ++target) {
    const int fd = io[target] == kChildDevNull ? devnull_fd : io[target];
    if (fd != kChildInherit && fd != target) ::dup2(fd, target);
  }
  // signals: nothing blocked, the ones this program handles at their defaults
  struct sigaction dfl {};
  dfl.sa_handler = SIG_DFL;
  sigemptyset(&dfl.sa_mask);
  for (int sig : {SIGINT, SIGTERM, SIGPIPE}) ::sigaction(sig, &dfl, nullptr);
  sigset_t none;
  sigemptyset(&none);
  ::sigprocmask(SIG_SETMASK, &none, nullptr);
  ::execv(program, argv);
  // tell the parent why, and the reader of the child's stderr what
  const int err = errno;
  WriteFromChild(status_fd, reinterpret_cast<const char*>(&err), sizeof(err));
  WriteFromChild(2, o.exec_failure_text.data(), o.exec_failure_text.size());
  ::_exit(127);
}

// reads the exec errno the child sent (0 when the pipe closed on exec)
int ReadExecErrno(int status_fd) {
  int err = 0;
  for (;;) {
    const ssize_t k = ::read(status_fd, &err, sizeof(err));
    if (k < 0 && errno == EINTR) continue;
    return k == static_cast<ssize_t>(sizeof(err)) ? err : 0;
  }
}

// reads fd to its end into *out
void ReadAll(int fd, std::string* out) {
  char buf[4096];
  for (;;) {
    const ssize_t k = ::read(fd, buf, sizeof(buf));
    if (k < 0 && errno == EINTR) continue;
    if (k <= 0) return;
    out->append(buf, static_cast<std::size_t>(k));
  }
}

}  // namespace

Child StartChild(const std::vector<std::string>& argv, const ChildOptions& options) {
  if (argv.empty()) throw std::invalid_argument("StartChild: no program");
  // everything the child needs, made before the fork
  const std::string program = ResolveProgram(argv[0]);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const int devnull = ::open("/dev/null", O_RDWR | O_CLOEXEC);
  int status[2];
  if (devnull < 0 || ::pipe2(status, O_CLOEXEC) != 0) {
    const int err = errno;
    if (devnull >= 0) ::close(devnull);
    throw std::runtime_error(std::string("cannot start ") + argv[0] + ": " + std::strerror(err));
  }
  const pid_t parent = ::getpid();
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::close(status[0]);
    ExecChild(program.c_str(), args.data(), options, devnull, parent, status[1]);
  }
  const int fork_errno = errno;
  ::close(status[1]);
  ::close(devnull);
  if (pid < 0) {
    ::close(status[0]);
    throw std::runtime_error(std::string("fork failed: ") + std::strerror(fork_errno));
  }
  const int exec_errno = ReadExecErrno(status[0]);
  ::close(status[0]);
  return Child{pid, exec_errno};
}

int WaitChild(pid_t pid) {
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) return -1;
  }
  return status;
}

int ExitCode(int wait_status, int otherwise) {
  if (wait_status < 0) return otherwise;
  if (WIFEXITED(wait_status)) return WEXITSTATUS(wait_status);
  if (WIFSIGNALED(wait_status)) return 128 + WTERMSIG(wait_status);
  return otherwise;
}

int RunProgram(const std::vector<std::string>& argv) {
  std::cout.flush();
  std::cerr.flush();
  ChildOptions o;
  o.stdin_fd = kChildInherit;
  Child child;
  try {
    child = StartChild(argv, o);
  } catch (const std::runtime_error&) {
    return 127;
  }
  return ExitCode(WaitChild(child.pid), 127);
}

Captured RunCapture(const std::vector<std::string>& argv, bool with_stderr) {
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe failed: ") + std::strerror(errno));
  ChildOptions o;
  o.stdout_fd = fds[1];
  o.stderr_fd = with_stderr ? fds[1] : kChildDevNull;
  Child child;
  try {
    child = StartChild(argv, o);
  } catch (...) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw;
  }
  ::close(fds[1]);
  Captured c;
  ReadAll(fds[0], &c.output);
  ::close(fds[0]);
  c.exit_code = ExitCode(WaitChild(child.pid), 1);
  c.exec_errno = child.exec_errno;
  if (c.exec_errno != 0) c.output += "cannot run " + argv[0] + ": " + std::strerror(c.exec_errno) + "\n";
  return c;
}

std::string SignalName(int sig) {
  switch (sig) {
    case SIGABRT: return "SIGABRT";
    case SIGSEGV: return "SIGSEGV";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGBUS: return "SIGBUS";
    case SIGFPE: return "SIGFPE";
    case SIGILL: return "SIGILL";
    case SIGHUP: return "SIGHUP";
    case SIGPIPE: return "SIGPIPE";
    case SIGALRM: return "SIGALRM";
    case SIGTRAP: return "SIGTRAP";
    case SIGXCPU: return "SIGXCPU";
    case SIGUSR1: return "SIGUSR1";
    case SIGUSR2: return "SIGUSR2";
    default: return "signal " + std::to_string(sig);
  }
}

}  // namespace asaa::sim
