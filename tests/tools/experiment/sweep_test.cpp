// The `asaa` binary as a user drives it: a sweep killed with SIGKILL and
// resumed ends with the same summary.csv as an uninterrupted one; shards
// merge to the same; a run that aborts or throws is recorded as failed and
// the rest complete; regress passes on its own baseline and fails on one
// edited to be better than the code; report writes summary.md.

#include <fcntl.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "sim/meters/metrics.hpp"
#include "tools/experiment/summary.hpp"
#include "tools/experiment/sweep.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const std::string& Root() {
  static const test::ScratchDir dir("sweep_test");  // removed at exit
  return dir.path();
}

std::string Slurp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

void Write(const std::string& path, const std::string& text) {
  fs::create_directories(fs::path(path).parent_path());
  std::ofstream(path) << text;
}

/// Starts `asaa args...` in its own process group, output into `log`.
pid_t Start(const std::vector<std::string>& args, const std::string& log) {
  std::vector<std::string> argv = {ASAA_BINARY};
  argv.insert(argv.end(), args.begin(), args.end());
  const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  sim::ChildOptions o;
  o.stdin_fd = sim::kChildInherit;
  o.stdout_fd = fd >= 0 ? fd : sim::kChildInherit;
  o.stderr_fd = o.stdout_fd;
  o.own_process_group = true;
  const sim::Child child = sim::StartChild(argv, o);
  if (fd >= 0) close(fd);
  return child.pid;
}

/// Runs `asaa args...`; its exit code (128 + signal when killed) and output.
int Asaa(const std::vector<std::string>& args, std::string* output = nullptr) {
  const std::string log = Root() + "/log." + std::to_string(getpid()) + ".txt";
  fs::create_directories(Root());
  const int status = sim::WaitChild(Start(args, log));
  if (output) *output = Slurp(log);
  return sim::ExitCode(status, 127);
}

// 2 paradigms x 2 seeds of a half-second street episode
std::string TinyExperiment(const std::string& name, const std::string& extra = "") {
  const std::string path = Root() + "/" + name + ".yaml";
  Write(path, "name: " + name + R"(
scenarios:
  - file: scenarios/street.yaml
    seeds: [1, 2]
    sets: ["task.timeout_s=0.5"]
paradigms: [asaa, yaw_velocity]
jobs: 2
)" + extra);
  return path;
}

std::vector<std::string> RunFolders(const std::string& dir) {
  std::vector<std::string> names;
  if (!fs::exists(dir + "/runs")) return names;
  for (const auto& e : fs::directory_iterator(dir + "/runs")) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(Sweep, KilledAndResumedGivesTheSameSummary) {
  const std::string exp = TinyExperiment("tiny");
  const std::string full = Root() + "/full", killed = Root() + "/killed";
  fs::remove_all(full);
  fs::remove_all(killed);
  std::string out;
  ASSERT_EQ(Asaa({"sweep", exp, "--jobs", "2", "--out", full}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("[4/4] done 4 failed 0"));
  const std::string reference = Slurp(full + "/summary.csv");
  ASSERT_FALSE(reference.empty());
  EXPECT_EQ(std::count(reference.begin(), reference.end(), '\n'), 5);  // header + 4 runs
  EXPECT_THAT(reference, HasSubstr("\nstreet__asaa__base__s1,base,street,asaa,1,"));
  EXPECT_THAT(reference, testing::Not(HasSubstr("wall_time_s")));
  EXPECT_THAT(Slurp(full + "/wall_clock.csv"), HasSubstr("street__yaw_velocity__base__s2,"));

  // one run at a time; SIGKILL the whole process group once a run has finished
  const pid_t pid = Start({"sweep", exp, "--jobs", "1", "--out", killed}, Root() + "/killed.log");
  bool finished_one = false;
  for (int i = 0; i < 3000 && !finished_one; ++i) {
    for (const std::string& n : RunFolders(killed)) finished_one |= n.find(".tmp.") == std::string::npos;
    if (!finished_one) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(finished_one);
  kill(-pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status));
  EXPECT_FALSE(fs::exists(killed + "/summary.csv"));
  // without --resume the folder is refused rather than overwritten
  EXPECT_EQ(Asaa({"sweep", exp, "--out", killed}, &out), 2);
  EXPECT_THAT(out, HasSubstr("pass --resume"));

  ASSERT_EQ(Asaa({"sweep", exp, "--jobs", "2", "--out", killed, "--resume"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("already finished"));
  EXPECT_EQ(Slurp(killed + "/summary.csv"), reference);
  const std::vector<std::string> folders = RunFolders(killed);
  EXPECT_EQ(folders, (std::vector<std::string>{"street__asaa__base__s1", "street__asaa__base__s2",
                                               "street__yaw_velocity__base__s1", "street__yaw_velocity__base__s2"}));

  // a second resume runs nothing and changes nothing
  ASSERT_EQ(Asaa({"sweep", exp, "--out", killed, "--resume"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("(0 run now, 4 kept)"));
  EXPECT_EQ(Slurp(killed + "/summary.csv"), reference);

  // two shards merged give the same summary
  const std::string s1 = Root() + "/shard1", s2 = Root() + "/shard2", merged = Root() + "/merged";
  for (const std::string& d : {s1, s2, merged}) fs::remove_all(d);
  ASSERT_EQ(Asaa({"sweep", exp, "--out", s1, "--shard", "1/2"}, &out), 0) << out;
  EXPECT_EQ(Asaa({"merge", "--out", merged, s1}, &out), 1);  // shard 2 missing
  EXPECT_THAT(out, HasSubstr("2 of 4 runs are in no shard"));
  // the summary names the runs without a result instead of leaving them out
  const std::vector<SummaryRow> partial = ReadSummary(merged + "/summary.csv");
  ASSERT_EQ(partial.size(), 4u);
  int missing = 0;
  for (const SummaryRow& r : partial) missing += r.Missing() ? 1 : 0;
  EXPECT_EQ(missing, 2);
  ASSERT_EQ(Asaa({"sweep", exp, "--out", s2, "--shard", "2/2"}, &out), 0) << out;
  ASSERT_EQ(Asaa({"merge", "--out", merged, s1, s2}, &out), 0) << out;
  EXPECT_EQ(Slurp(merged + "/summary.csv"), reference);

  // the report over the sweep
  ASSERT_EQ(Asaa({"report", full}, &out), 0) << out;
  const std::string md = Slurp(full + "/summary.md");
  EXPECT_THAT(md, HasSubstr("## street"));
  EXPECT_THAT(md, HasSubstr("Change against `yaw_velocity`"));
}

// the pids of the processes whose parent is `parent`
std::vector<pid_t> Children(pid_t parent) {
  std::vector<pid_t> out;
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream in(e.path() / "stat");
    std::string line;
    if (!std::getline(in, line)) continue;
    const size_t close = line.rfind(')');  // "pid (comm) state ppid ..."
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid == parent) out.push_back(static_cast<pid_t>(std::stoi(name)));
  }
  return out;
}

TEST(Sweep, ARunKilledFromOutsideIsRunAgainOnResume) {
  const std::string exp = TinyExperiment("outside");
  const std::string full = Root() + "/outside_full", dir = Root() + "/outside";
  fs::remove_all(full);
  fs::remove_all(dir);
  std::string out;
  ASSERT_EQ(Asaa({"sweep", exp, "--jobs", "2", "--out", full}, &out), 0) << out;
  const std::string reference = Slurp(full + "/summary.csv");
  // one run at a time; SIGKILL the first child as the OOM killer would
  const pid_t pid = Start({"sweep", exp, "--jobs", "1", "--out", dir}, Root() + "/outside.log");
  bool killed = false;
  for (int i = 0; i < 3000 && !killed; ++i) {
    for (pid_t c : Children(pid)) killed |= kill(c, SIGKILL) == 0;
    if (!killed) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(killed);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 1);  // a run failed
  EXPECT_THAT(Slurp(Root() + "/outside.log"), HasSubstr("failed (killed by signal SIGKILL)"));
  ASSERT_EQ(Asaa({"sweep", exp, "--jobs", "2", "--out", dir, "--resume"}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("killed by signal SIGKILL, from outside the run); running it again"));
  EXPECT_EQ(Slurp(dir + "/summary.csv"), reference);
}

TEST(Sweep, AbortingRunIsRecordedAndTheRestComplete) {
  const std::string exp = TinyExperiment("faults", R"(variants:
  - {name: ok}
  - {name: abort, sets: ["debug.fault=abort"]}
  - {name: throw, sets: ["debug.fault=throw"]}
)");
  const std::string dir = Root() + "/faults";
  fs::remove_all(dir);
  std::string out;
  // the sweep goes on past its failed runs, then exits 1 and says where the reasons are
  ASSERT_EQ(Asaa({"sweep", exp, "--out", dir}, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("[12/12] done 4 failed 8"));
  EXPECT_THAT(out, HasSubstr("sweep: 8 of 12 runs failed; the reasons are in " + dir +
                             "/runs/<run>/metrics.json (failure_reason) and stderr.txt\n"));
  // deterministic failures stay failed on --resume, and are run again with --retry-failed
  ASSERT_EQ(Asaa({"sweep", exp, "--out", dir, "--resume"}, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("(0 run now, 12 kept), 8 failed"));
  ASSERT_EQ(Asaa({"sweep", exp, "--out", dir, "--resume", "--retry-failed"}, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("(8 run now, 4 kept), 8 failed"));
  EXPECT_EQ(Asaa({"sweep", exp, "--out", dir, "--retry-failed"}, &out), 2);
  EXPECT_THAT(out, HasSubstr("--retry-failed: needs --resume"));
  const std::vector<SummaryRow> rows = ReadSummary(dir + "/summary.csv");
  ASSERT_EQ(rows.size(), 12u);
  for (const SummaryRow& r : rows) {
    SCOPED_TRACE(r.run_id);
    const std::string reason = r.values.at("failure_reason");
    if (r.variant == "ok") {
      EXPECT_NE(r.values.at("status"), "failed");
    } else {
      EXPECT_EQ(r.values.at("status"), "failed");
      EXPECT_THAT(reason, HasSubstr(r.variant == "abort" ? "killed by signal SIGABRT" : "exit status 2"));
      EXPECT_EQ(r.values.at("paradigm"), r.paradigm);
      EXPECT_EQ(r.values.at("scenario"), "street");
    }
  }
  // the run folder holds the child's stderr and the record
  const auto m = sim::ParseFlatJson(Slurp(dir + "/runs/street__asaa__abort__s1/metrics.json"));
  EXPECT_EQ(m.at("status"), "failed");
  EXPECT_TRUE(fs::exists(dir + "/runs/street__asaa__abort__s1/stderr.txt"));
}

TEST(Regress, PassesOnItsBaselineFailsOnABetterOne) {
  // collisions are made to happen (start beside a pole, the rotors touching it:
  // config check refuses a start within planner.robot_radius_m of an object, so
  // the radius is shrunk below the 0.09 m), and no tolerance
  const std::string exp = Root() + "/reg.yaml";
  Write(exp, R"(name: reg
scenarios:
  - file: scenarios/street.yaml
    seeds: [1]
    sets: ["task.timeout_s=1.5", "planner.robot_radius_m=0.05", "task.start_W=[6.0, 3.25, 1.5]"]
paradigms: [asaa, yaw_velocity]
regress: {abs_tolerance: 0, rel_tolerance: 0}
)");
  const std::string dir = Root() + "/regress", baseline = Root() + "/reg-baseline.json";
  fs::remove_all(dir);
  fs::remove(baseline);
  std::string out;
  // no baseline yet: an error, not a pass
  EXPECT_EQ(Asaa({"regress", exp, "--out", dir, "--baseline", baseline}, &out), 2);
  EXPECT_THAT(out, HasSubstr("--update-baseline"));
  ASSERT_EQ(Asaa({"regress", exp, "--out", dir, "--baseline", baseline, "--update-baseline"}, &out), 0) << out;
  const std::string text = Slurp(baseline);
  EXPECT_THAT(text, HasSubstr("\"street/asaa/collisions\": "));
  ASSERT_EQ(Asaa({"regress", exp, "--out", dir, "--baseline", baseline}, &out), 0) << out;
  EXPECT_THAT(out, HasSubstr("regress: passed"));

  // the baseline edited to one collision fewer than the code makes
  std::string edited = "{\n  \"experiment\": \"reg\"";
  bool lowered = false;
  for (const auto& [k, v] : sim::ParseFlatJson(text)) {
    if (k == "experiment") continue;
    std::string value = v;
    if (k == "street/asaa/collisions") {
      ASSERT_GT(std::stod(v), 0.0) << "the pole should be hit";
      value = std::to_string(static_cast<int>(std::stod(v)) - 1);
      lowered = true;
    }
    edited += ",\n  \"" + k + "\": " + value;
  }
  edited += "\n}\n";
  ASSERT_TRUE(lowered);
  const std::string better = Root() + "/reg-better.json";
  Write(better, edited);
  ASSERT_EQ(Asaa({"regress", exp, "--out", dir, "--baseline", better}, &out), 1) << out;
  EXPECT_THAT(out, HasSubstr("regress: FAILED: 1 regressions"));
  EXPECT_THAT(out, testing::MatchesRegex("(.|\n)*street/asaa +collisions +[0-9]+ +[0-9]+ +[0-9]+ +REGRESSION(.|\n)*"));
}

TEST(Sweep, MalformedExperimentFailsBeforeRunning) {
  const std::string path = Root() + "/bad.yaml";
  Write(path, "name: bad\nscenarios:\n  - file: scenarios/street.yaml\n    seedz: [1]\n");
  std::string out;
  EXPECT_EQ(Asaa({"sweep", path, "--out", Root() + "/bad"}, &out), 2);
  EXPECT_THAT(out, HasSubstr("error: " + path + ":4:5: scenarios[0].seedz: unknown key"));
  EXPECT_FALSE(fs::exists(Root() + "/bad/runs"));
}

// the ETA weighs runs by what they are: arena runs of 600 s are not street runs of 40 s
TEST(SweepEta, EachRunCountsItsOwnKindOfTime) {
  auto run = [](const std::string& scenario, double timeout) {
    PlannedRun r;
    r.scenario = scenario;
    r.variant = "base";
    r.timeout_s = timeout;
    return r;
  };
  const std::vector<PlannedRun> runs = {run("street", 120), run("street", 120), run("arena", 600),
                                        run("arena", 600)};
  std::vector<RunProgress> p(4);
  p[0] = {true, 10.0, 40.0};
  p[1] = {true, 10.0, 40.0};
  p[2] = {false, 30.0, 0.0};  // running for 30 s
  // no arena run finished: the share of its timeout the finished runs flew
  // (40 of 120 s) of 600 s, at 20 s of wall per 80 s of sim = 50 s each (not
  // the timeout's 150 s: a sweep of runs that end early got a 5x too long ETA)
  EXPECT_DOUBLE_EQ(EstimateRemainingWall(runs, p, 2), ((50.0 - 30.0) + 50.0) / 2.0);
  // once one has finished, the others of its kind take as long
  p[2] = {true, 200.0, 500.0};
  EXPECT_DOUBLE_EQ(EstimateRemainingWall(runs, p, 2), 200.0 / 2.0);
  p[3] = {true, 190.0, 480.0};
  EXPECT_DOUBLE_EQ(EstimateRemainingWall(runs, p, 2), 0.0);
  // a new variant of a scenario that has finished runs: that scenario's sim time
  std::vector<PlannedRun> more = runs;
  more.push_back(run("street", 120));
  more.back().variant = "authors";
  p.push_back({false, 0.0, 0.0});
  EXPECT_DOUBLE_EQ(EstimateRemainingWall(more, p, 1), 40.0 * (410.0 / 1060.0));
}

}  // namespace
}  // namespace asaa::tools
