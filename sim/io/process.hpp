#pragma once
// Child processes, started one way for the whole program: the runs of a
// sweep, ffmpeg for videos, the report's figure script, sbatch and squeue.
// fork + execv with the program looked up on PATH before the fork, so the
// child does only async-signal-safe work (this process may have threads);
// a close-on-exec pipe tells the parent whether the exec succeeded.

#include <string>
#include <vector>

#include <sys/types.h>

namespace asaa::sim {

/// A standard stream of the child: one of this process's descriptors, or
/// one of these.
inline constexpr int kChildDevNull = -1;  // /dev/null
inline constexpr int kChildInherit = -2;  // this process's own stream

struct ChildOptions {
  int stdin_fd = kChildDevNull;
  int stdout_fd = kChildInherit;
  int stderr_fd = kChildInherit;
  bool own_process_group = false;  // leads its own group: a terminal's Ctrl-C reaches only this process
  bool die_with_parent = false;    // SIGKILL when this process dies (PR_SET_PDEATHSIG)
  std::string exec_failure_text;   // written to the child's stderr when the exec fails
};

/// A started child: its pid, and the errno of its exec (0: it runs the
/// program; else it has exited with 127 and must still be waited for).
struct Child {
  pid_t pid = -1;
  int exec_errno = 0;
};

/// Starts argv[0] (looked up on PATH unless it holds a '/') with argv. The
/// child starts with no blocked signals and SIGINT, SIGTERM and SIGPIPE at
/// their defaults. Throws std::runtime_error when fork or pipe fail.
[[nodiscard]] Child StartChild(const std::vector<std::string>& argv, const ChildOptions& options);

/// Waits for the child, retrying on EINTR: its wait status, -1 when it
/// cannot be waited for.
[[nodiscard]] int WaitChild(pid_t pid);

/// An exit code of a wait status: the exit status, 128 + signal when
/// killed, `otherwise` when neither (or when the status is -1).
[[nodiscard]] int ExitCode(int wait_status, int otherwise);

/// Runs argv with this process's standard streams to its end: its exit
/// code, 127 when it cannot be started, 128 + signal when killed.
[[nodiscard]] int RunProgram(const std::vector<std::string>& argv);

struct Captured {
  int exit_code = 0;    // as ExitCode(status, 1); 127 when the program cannot be started
  int exec_errno = 0;   // why it could not be started (0: it ran)
  std::string output;   // its stdout (and stderr, with_stderr); "cannot run X: reason\n" when not started
};

/// Runs argv to its end, its stdout (with its stderr when `with_stderr`,
/// else stderr to /dev/null) read into Captured::output.
[[nodiscard]] Captured RunCapture(const std::vector<std::string>& argv, bool with_stderr);

/// "SIGKILL", "SIGTERM", ... or "signal N".
[[nodiscard]] std::string SignalName(int sig);

}  // namespace asaa::sim
