#include "tools/experiment/process_pool.hpp"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <ctime>
#include <map>
#include <stdexcept>

#include <fcntl.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include "sim/io/process.hpp"

namespace asaa::tools {
namespace {

using Clock = std::chrono::steady_clock;

volatile std::sig_atomic_t g_interrupt = 0;

void OnInterrupt(int sig) { g_interrupt = sig; }

/// Installs SIGINT/SIGTERM handlers for the lifetime of the object.
class InterruptGuard {
 public:
  InterruptGuard() {
    g_interrupt = 0;
    struct sigaction sa {};
    sa.sa_handler = &OnInterrupt;
    sigemptyset(&sa.sa_mask);
    sa.sa_flags = 0;
    sigaction(SIGINT, &sa, &old_int_);
    sigaction(SIGTERM, &sa, &old_term_);
  }
  ~InterruptGuard() {
    sigaction(SIGINT, &old_int_, nullptr);
    sigaction(SIGTERM, &old_term_, nullptr);
  }
  InterruptGuard(const InterruptGuard&) = delete;
  InterruptGuard& operator=(const InterruptGuard&) = delete;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

struct Running {
  std::size_t item = 0;
  Clock::time_point start;
};

void Nap() {
  struct timespec ts {0, 20 * 1000 * 1000};
  ::nanosleep(&ts, nullptr);
}

// starts a task with stdin /dev/null and stdout/stderr into its files
pid_t Start(const PoolTask& task) {
  const int out_fd = ::open(task.stdout_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  const int err_fd = ::open(task.stderr_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (out_fd < 0 || err_fd < 0) {
    if (out_fd >= 0) ::close(out_fd);
    if (err_fd >= 0) ::close(err_fd);
    throw std::runtime_error(task.stderr_path + ": cannot create the run's log files");
  }
  sim::ChildOptions o;
  o.stdout_fd = out_fd;
  o.stderr_fd = err_fd;
  o.own_process_group = true;
  o.die_with_parent = true;
  o.exec_failure_text = "asaa sweep: cannot execute the run binary\n";
  sim::Child child;
  try {
    child = sim::StartChild(task.argv, o);
  } catch (...) {
    ::close(out_fd);
    ::close(err_fd);
    throw;
  }
  ::close(out_fd);
  ::close(err_fd);
  return child.pid;
}

// what `ended` learns of a child waited for now
PoolExit ExitOf(const Running& job, int status, const struct rusage& ru,
                const std::map<pid_t, Running>& running) {
  PoolExit e;
  const Clock::time_point now = Clock::now();
  e.wait_status = status;
  e.wall_s = std::chrono::duration<double>(now - job.start).count();
  e.peak_rss_mb = static_cast<double>(ru.ru_maxrss) / 1024.0;  // ru_maxrss in KiB
  const auto seconds = [](const struct timeval& tv) { return static_cast<double>(tv.tv_sec) + 1e-6 * static_cast<double>(tv.tv_usec); };
  e.cpu_s = seconds(ru.ru_utime) + seconds(ru.ru_stime);
  for (const auto& [pid, other] : running) {
    e.running.emplace_back(other.item, std::chrono::duration<double>(now - other.start).count());
  }
  return e;
}

// the running children get SIGTERM, then SIGKILL after 2 s; `stopped` for each as it ends
void StopAll(std::map<pid_t, Running>* running, const PoolHooks& hooks) {
  for (const auto& [pid, job] : *running) ::kill(pid, SIGTERM);
  const Clock::time_point deadline = Clock::now() + std::chrono::seconds(2);
  while (!running->empty()) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0) {
      const auto it = running->find(pid);
      if (it != running->end()) {
        const std::size_t item = it->second.item;
        running->erase(it);
        hooks.stopped(item);
      }
      continue;
    }
    if (pid < 0 && errno == ECHILD) break;
    if (Clock::now() > deadline) {
      for (const auto& [p, job] : *running) ::kill(p, SIGKILL);
    }
    Nap();
  }
}

}  // namespace

int RunPool(const std::vector<std::size_t>& items, int jobs, const PoolHooks& hooks) {
  InterruptGuard guard;
  std::map<pid_t, Running> running;
  std::size_t next = 0;
  while (next < items.size() || !running.empty()) {
    // start children up to `jobs`, none once interrupted
    while (g_interrupt == 0 && static_cast<int>(running.size()) < jobs && next < items.size()) {
      const std::size_t item = items[next++];
      const pid_t pid = Start(hooks.start(item));
      running[pid] = Running{item, Clock::now()};
    }
    if (g_interrupt != 0) break;
    // reap one that ended, else wait a little
    int status = 0;
    struct rusage ru {};
    const pid_t pid = ::wait4(-1, &status, WNOHANG, &ru);
    if (pid > 0) {
      const auto it = running.find(pid);
      if (it == running.end()) continue;  // not ours
      const Running job = it->second;
      running.erase(it);
      hooks.ended(job.item, ExitOf(job, status, ru, running));
      continue;
    }
    if (pid < 0 && errno != EINTR && errno != ECHILD) {
      throw std::runtime_error(std::string("sweep: wait failed: ") + std::strerror(errno));
    }
    Nap();
  }
  if (g_interrupt == 0) return 0;
  StopAll(&running, hooks);
  return g_interrupt;
}

}  // namespace asaa::tools
