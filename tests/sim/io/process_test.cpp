// sim/io/process: children started one way (PATH lookup, streams, exit
// codes, exec failures reported to the parent, the options of a sweep's child).
#include "sim/io/process.hpp"

#include <csignal>
#include <fstream>
#include <iterator>
#include <string>

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

namespace asaa::sim {
namespace {

using ::testing::HasSubstr;

TEST(Process, CaptureReadsStdoutAndTheExitCode) {
  const Captured c = RunCapture({"sh", "-c", "echo out; echo err >&2; exit 3"}, true);
  EXPECT_EQ(c.exit_code, 3);
  EXPECT_EQ(c.exec_errno, 0);
  EXPECT_THAT(c.output, HasSubstr("out\n"));
  EXPECT_THAT(c.output, HasSubstr("err\n"));
}

TEST(Process, CaptureWithoutStderrDropsIt) {
  const Captured c = RunCapture({"sh", "-c", "echo out; echo err >&2"}, false);
  EXPECT_EQ(c.exit_code, 0);
  EXPECT_EQ(c.output, "out\n");
}

TEST(Process, AMissingProgramIsReportedToTheParent) {
  const Captured c = RunCapture({"asaa-no-such-program-xyz"}, true);
  EXPECT_EQ(c.exit_code, 127);
  EXPECT_EQ(c.exec_errno, ENOENT);
  EXPECT_THAT(c.output, HasSubstr("cannot run asaa-no-such-program-xyz: No such file or directory"));
  EXPECT_EQ(RunProgram({"asaa-no-such-program-xyz"}), 127);
}

TEST(Process, KilledChildGives128PlusTheSignal) {
  EXPECT_EQ(RunProgram({"sh", "-c", "kill -TERM $$"}), 128 + SIGTERM);
  EXPECT_EQ(ExitCode(-1, 7), 7);
}

TEST(Process, ChildStartsWithDefaultSignalsAndNothingBlocked) {
  // an ignored SIGTERM and a blocked SIGINT here do not reach the child
  struct sigaction ign {}, old {};
  ign.sa_handler = SIG_IGN;
  sigaction(SIGTERM, &ign, &old);
  sigset_t block, old_mask;
  sigemptyset(&block);
  sigaddset(&block, SIGINT);
  sigprocmask(SIG_BLOCK, &block, &old_mask);
  const int code = RunProgram({"sh", "-c", "kill -TERM $$; exit 0"});
  const Captured mask = RunCapture({"sh", "-c", "grep SigBlk /proc/self/status"}, true);
  sigprocmask(SIG_SETMASK, &old_mask, nullptr);
  sigaction(SIGTERM, &old, nullptr);
  EXPECT_EQ(code, 128 + SIGTERM);
  EXPECT_THAT(mask.output, HasSubstr("0000000000000000"));
}

TEST(Process, StreamsGoToTheGivenFilesAndTheChildLeadsItsGroup) {
  const test::ScratchDir dir("process_test");
  const std::string out = dir / "out.txt";
  const int fd = ::open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  ASSERT_GE(fd, 0);
  ChildOptions o;
  o.stdout_fd = fd;
  o.stderr_fd = fd;
  o.own_process_group = true;
  o.die_with_parent = true;
  const Child child = StartChild({"/bin/sh", "-c", "echo pgid=$(ps -o pgid= -p $$ | tr -d ' ') pid=$$"}, o);
  ::close(fd);
  EXPECT_EQ(child.exec_errno, 0);
  EXPECT_EQ(ExitCode(WaitChild(child.pid), -1), 0);
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, "pgid=" + std::to_string(child.pid) + " pid=" + std::to_string(child.pid) + "\n");
}

TEST(Process, ExecFailureTextGoesToTheChildsStderr) {
  int fds[2];
  ASSERT_EQ(::pipe2(fds, O_CLOEXEC), 0);
  ChildOptions o;
  o.stderr_fd = fds[1];
  o.exec_failure_text = "cannot execute the run binary\n";
  const Child child = StartChild({"/nonexistent/asaa"}, o);
  ::close(fds[1]);
  char buf[128] = {};
  const ssize_t n = ::read(fds[0], buf, sizeof(buf) - 1);
  ::close(fds[0]);
  EXPECT_EQ(child.exec_errno, ENOENT);
  EXPECT_EQ(ExitCode(WaitChild(child.pid), -1), 127);
  EXPECT_EQ(std::string(buf, n > 0 ? static_cast<std::size_t>(n) : 0), "cannot execute the run binary\n");
}

TEST(Process, SignalNames) {
  EXPECT_EQ(SignalName(SIGKILL), "SIGKILL");
  EXPECT_EQ(SignalName(SIGTERM), "SIGTERM");
  EXPECT_EQ(SignalName(64), "signal 64");
}

}  // namespace
}  // namespace asaa::sim
