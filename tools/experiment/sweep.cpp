#include "tools/experiment/sweep.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <stdexcept>

#include <sys/wait.h>
#include <unistd.h>

#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "sim/io/process.hpp"
#include "sim/meters/metrics.hpp"
#include "sim/config/yaml_config.hpp"
#include "scenarios/revision.hpp"
#include "tools/experiment/option_error.hpp"
#include "tools/experiment/process_pool.hpp"
#include "tools/experiment/summary.hpp"


namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

std::string FormatDuration(double s) {
  if (!(s >= 0.0) || !std::isfinite(s)) return "?";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600) {
    std::snprintf(buf, sizeof(buf), "%ldh%02ldm", t / 3600, (t % 3600) / 60);
  } else if (t >= 60) {
    std::snprintf(buf, sizeof(buf), "%ldm%02lds", t / 60, t % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lds", t);
  }
  return buf;
}

/// The last `n` non-empty lines of a file, joined by " | " (at most ~600 chars).
std::string TailLines(const std::string& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return "";
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) {
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty()) lines.push_back(line);
  }
  std::string out;
  const std::size_t first = lines.size() > n ? lines.size() - n : 0;
  for (std::size_t i = first; i < lines.size(); ++i) out += (out.empty() ? "" : " | ") + lines[i];
  if (out.size() > 600) out = "..." + out.substr(out.size() - 600);
  return out;
}

/// This machine's host name ("" when unknown).
std::string HostName() {
  char buf[256] = {};
  return ::gethostname(buf, sizeof(buf) - 1) == 0 ? std::string(buf) : std::string();
}

/// The CPU's model name from /proc/cpuinfo ("" when unknown).
std::string CpuModel() {
  std::ifstream in("/proc/cpuinfo");
  std::string line;
  while (std::getline(in, line)) {
    if (line.rfind("model name", 0) != 0) continue;
    const std::size_t colon = line.find(':');
    if (colon != std::string::npos) return line.substr(line.find_first_not_of(" \t", colon + 1));
  }
  return "";
}

/// The running binary as children exec it: /proc/self/exe names this
/// process's image even when the file is rebuilt during a long sweep.
std::string SelfExe() { return "/proc/self/exe"; }

/// True when `binary run --help` mentions --video (the video feature exists).
bool RunSupportsVideo(const std::string& binary) {
  try {
    return sim::RunCapture({binary, "run", "--help"}, false).output.find("--video") != std::string::npos;
  } catch (const std::exception&) {
    return false;
  }
}

// the exit text of a run folder's process when a signal from outside the run
// ended it (killed, out of memory, the machine stopping), else ""
std::string KilledFromOutside(const std::string& run_dir) {
  if (!fs::exists(run_dir + "/process.json")) return "";
  const auto p = sim::ParseFlatJson(sim::ReadTextFile(run_dir + "/process.json"));
  const auto it = p.find("exit");
  if (it == p.end()) return "";
  for (const char* sig : {"SIGKILL", "SIGTERM", "SIGINT", "SIGHUP", "SIGQUIT", "SIGXCPU", "SIGPIPE"}) {
    if (it->second == std::string("killed by signal ") + sig) return it->second;
  }
  return "";
}

/// "exit status N", "killed by signal SIGX", ...; *ok when it exited with 0.
std::string ExitText(int status, bool* ok) {
  *ok = false;
  if (WIFEXITED(status)) {
    *ok = WEXITSTATUS(status) == 0;
    return "exit status " + std::to_string(WEXITSTATUS(status));
  }
  if (WIFSIGNALED(status)) return "killed by signal " + sim::SignalName(WTERMSIG(status));
  return "ended with wait status " + std::to_string(status);
}

// how config_hash is computed (scenarios::HashText); a folder written with another is not resumed
constexpr const char* kConfigHashScheme = "fnv1a64";

/// Throws when DIR/runs already holds entries and resume is off (a folder
/// with runs is continued only on --resume).
void CheckRunsFolder(const std::string& runs_dir, bool resume) {
  if (!fs::exists(runs_dir)) return;
  if (resume) {
    // config_hash changed once, with the FNV-1a offset basis (issue 31): a
    // folder of older runs cannot be continued without mixing the two
    const std::string sweep_json = (fs::path(runs_dir).parent_path() / "sweep.json").string();
    if (fs::exists(sweep_json) &&
        sim::ReadTextFile(sweep_json).find("\"config_hash_scheme\": \"" + std::string(kConfigHashScheme) + "\"") ==
            std::string::npos)
      throw std::runtime_error(fs::path(runs_dir).parent_path().string() +
                               " was written by an asaa whose config_hash is computed otherwise (before the "
                               "FNV-1a fix): --resume would mix its runs with new ones; sweep into a new --out "
                               "folder");
    return;
  }
  std::size_t n = 0;
  for (const auto& entry : fs::directory_iterator(runs_dir)) {
    (void)entry;
    ++n;
  }
  if (n > 0) {
    throw std::runtime_error(runs_dir + " already holds " + std::to_string(n) +
                             " entries: pass --resume to continue that sweep, or choose another --out");
  }
}

/// DIR/sweep.json: what ran where and when (the report's "experiment"
/// section); `finished_utc` and `wall_s` once the sweep has ended.
void WriteSweepJson(const std::string& out, const SweepPlan& plan, const SweepOptions& options,
                    std::size_t runs_in_shard, const std::string& started_utc, const std::string& finished_utc,
                    double wall_s) {
  sim::JsonObject o;
  o.String("experiment", plan.experiment.name)
      .String("experiment_file", plan.experiment_path)
      .String("shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count))
      .Raw("runs_total", std::to_string(plan.runs.size()))
      .Raw("runs_in_shard", std::to_string(runs_in_shard))
      .String("started_utc", started_utc)
      .String("host", HostName())
      .String("cpu", CpuModel())
      .Raw("cores", std::to_string(::sysconf(_SC_NPROCESSORS_ONLN)))
      .String("config_hash_scheme", kConfigHashScheme);
  if (!finished_utc.empty()) o.String("finished_utc", finished_utc).Raw("wall_s", sim::FormatDouble(wall_s));
  sim::WriteFileAtomic(out + "/sweep.json", o.Lines());
}

/// The runs (indices into `runs`) that this sweep runs: all without a result
/// of the current configuration; on resume a run that failed stays failed
/// unless it was killed from outside or `retry_failed`. Counts the rest in
/// result->skipped (and result->failed).
std::vector<std::size_t> PendingRuns(const std::vector<PlannedRun>& runs, const std::string& runs_dir,
                                     const SweepOptions& options, SweepResult* result, std::ostream& os) {
  // resume: drop unfinished temporary folders and runs made from another config
  if (options.resume) {
    for (const auto& entry : fs::directory_iterator(runs_dir)) {
      if (entry.path().filename().string().find(".tmp.") != std::string::npos) fs::remove_all(entry.path());
    }
  }
  std::vector<std::size_t> pending;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    const std::string dir = runs_dir + "/" + runs[i].id;
    if (fs::exists(dir + "/metrics.json")) {
      const auto m = sim::ParseFlatJson(sim::ReadTextFile(dir + "/metrics.json"));
      const auto h = m.find("config_hash");
      if (h != m.end() && h->second == runs[i].config_hash) {
        const bool failed = m.count("status") && m.at("status") == "failed";
        const std::string outside = failed ? KilledFromOutside(dir) : "";
        if (!failed || (outside.empty() && !options.retry_failed)) {
          ++result->skipped;
          if (failed) ++result->failed;
          continue;
        }
        os << "sweep: " << runs[i].id << ": failed ("
           << (outside.empty() ? "--retry-failed" : outside + ", from outside the run") << "); running it again\n";
        fs::remove_all(dir);
        pending.push_back(i);
        continue;
      }
      os << "sweep: " << runs[i].id << ": its configuration changed since it ran; running it again\n";
    }
    if (fs::exists(dir)) fs::remove_all(dir);
    pending.push_back(i);
  }
  return pending;
}

/// The runs of one sweep as the process pool sees them: the command line of
/// each, and what is kept of each when it ends.
class SweepRuns {
 public:
  SweepRuns(const SweepPlan& plan, const std::vector<PlannedRun>& runs, const std::string& runs_dir,
            const std::string& binary, int jobs, SweepResult* result, std::ostream& os)
      : plan_(plan), runs_(runs), runs_dir_(runs_dir), binary_(binary), jobs_(jobs), result_(result), os_(os),
        progress_(runs.size()), finished_(result->skipped) {}

  /// Marks the runs that still have to run (the others count as finished).
  void SetPending(const std::vector<std::size_t>& pending) {
    for (RunProgress& p : progress_) p.finished = true;
    for (std::size_t i : pending) progress_[i].finished = false;
  }
  [[nodiscard]] int finished() const { return finished_; }

  /// The child of run i: `asaa run` into a fresh temporary folder.
  PoolTask Task(std::size_t i);
  /// Keeps what run i left (a failed run gets a metrics.json saying why),
  /// moves its folder into place and prints the progress line.
  void Ended(std::size_t i, const PoolExit& exit);
  /// An interrupted run: its folder goes.
  void Stopped(std::size_t i) { fs::remove_all(TmpDir(i)); }

 private:
  [[nodiscard]] std::string TmpDir(std::size_t i) const {
    return runs_dir_ + "/" + runs_[i].id + ".tmp." + std::to_string(::getpid());
  }
  [[nodiscard]] bool VideoSupported();
  void WriteFailedMetrics(std::size_t i, const std::string& exit_text, const std::string& reason, double wall_s);
  void PrintProgress(std::size_t i, const PoolExit& exit, const std::string& run_status);

  const SweepPlan& plan_;
  const std::vector<PlannedRun>& runs_;
  const std::string runs_dir_, binary_;
  const int jobs_;
  SweepResult* result_;
  std::ostream& os_;
  std::vector<RunProgress> progress_;
  int finished_ = 0;
  bool video_checked_ = false, video_supported_ = false;
};

bool SweepRuns::VideoSupported() {
  // video hook: the run command records DIR/video.mp4 once it has --video
  if (!video_checked_) {
    video_supported_ = RunSupportsVideo(binary_);
    video_checked_ = true;
    if (!video_supported_) os_ << "sweep: `asaa run` has no --video yet; selected runs record none\n";
  }
  return video_supported_;
}

PoolTask SweepRuns::Task(std::size_t i) {
  const PlannedRun& r = runs_[i];
  const std::string tmp = TmpDir(i);
  fs::remove_all(tmp);
  fs::create_directories(tmp);
  std::vector<std::string> argv = {binary_, "run", r.scenario_file, "--paradigm", r.paradigm,
                                   "--seed", std::to_string(r.seed), "--out", tmp, "--quiet"};
  for (const std::string& s : r.sets) {
    argv.push_back("--set");
    argv.push_back(s);
  }
  if (plan_.strict) argv.push_back("--strict");
  if (r.video && VideoSupported()) argv.push_back("--video");
  if (plan_.experiment.clips.max_per_run > 0) {
    for (const std::string& a : {std::string("--clips"), std::to_string(plan_.experiment.clips.max_per_run),
                                 std::string("--video-size"), plan_.experiment.clips.size})
      argv.push_back(a);
  }
  return PoolTask{argv, tmp + "/stdout.txt", tmp + "/stderr.txt"};
}

void SweepRuns::WriteFailedMetrics(std::size_t i, const std::string& exit_text, const std::string& reason,
                                   double wall_s) {
  const PlannedRun& r = runs_[i];
  std::string why = reason.empty() ? exit_text : reason;
  const std::string tail = TailLines(TmpDir(i) + "/stderr.txt", 5);
  if (!tail.empty()) why += ": " + tail;
  sim::RunMetrics m;
  m.scenario = r.scenario_type;
  m.paradigm = r.paradigm;
  m.seed = static_cast<std::uint64_t>(r.seed);
  m.version = GitRevision();
  m.config_hash = r.config_hash;
  m.status = "failed";
  m.failure_reason = why;
  m.wall_time_s = wall_s;
  sim::WriteFileAtomic(TmpDir(i) + "/metrics.json", m.ToJson());
}

namespace {
bool OwnFailure(const std::string& exit_text, const std::string& tmp) {
  if (exit_text != "exit status 1" || !fs::exists(tmp + "/metrics.json")) return false;
  const auto m = sim::ParseFlatJson(sim::ReadTextFile(tmp + "/metrics.json"));
  return m.count("status") != 0 && m.at("status") == "failed";
}
}  // namespace

void SweepRuns::Ended(std::size_t i, const PoolExit& exit) {
  const PlannedRun& r = runs_[i];
  const std::string tmp = TmpDir(i);
  bool ok = false;
  const std::string exit_text = ExitText(exit.wait_status, &ok);
  std::string reason;
  if (ok && !fs::exists(tmp + "/metrics.json")) {
    ok = false;
    reason = exit_text + " but no metrics.json";
  }
  progress_[i].finished = true;
  progress_[i].wall_s = ok ? exit.wall_s : 0.0;  // a failed run says nothing of the others' time
  std::string run_status;
  if (ok) {
    const auto m = sim::ParseFlatJson(sim::ReadTextFile(tmp + "/metrics.json"));
    run_status = m.count("status") ? m.at("status") : "?";
    if (m.count("sim_time_s")) progress_[i].sim_s = std::strtod(m.at("sim_time_s").c_str(), nullptr);
  } else if (OwnFailure(exit_text, tmp)) {
    // a run that failed by itself (exit 1: a gaze policy that failed, --strict)
    // wrote its metrics.json with the whole reason: kept
    run_status = "failed";
  } else {
    WriteFailedMetrics(i, exit_text, reason, exit.wall_s);
    run_status = "failed (" + exit_text + ")";
  }
  char rss[64];
  std::snprintf(rss, sizeof(rss), "%.1f", exit.peak_rss_mb);
  sim::WriteFileAtomic(tmp + "/process.json", sim::JsonObject()
                                                  .String("run_id", r.id)
                                                  .String("exit", exit_text)
                                                  .Raw("process_wall_s", sim::FormatDouble(exit.wall_s))
                                                  .Raw("peak_rss_mb", rss)
                                                  .Lines());
  sim::MoveIntoPlace(tmp, runs_dir_ + "/" + r.id);
  if (run_status.compare(0, 6, "failed") == 0) ++result_->failed;
  ++result_->ran;
  ++finished_;
  PrintProgress(i, exit, run_status);
}

void SweepRuns::PrintProgress(std::size_t i, const PoolExit& exit, const std::string& run_status) {
  for (const auto& [other, wall_s] : exit.running) progress_[other].wall_s = wall_s;
  const double eta = EstimateRemainingWall(runs_, progress_, jobs_);
  os_ << "[" << finished_ << "/" << result_->total << "] done " << (finished_ - result_->failed) << " failed "
      << result_->failed << " eta " << FormatDuration(eta) << " " << runs_[i].id << " " << run_status << "\n";
  os_.flush();
}
}  // namespace

std::string UtcNow() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof(buf), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

double EstimateRemainingWall(const std::vector<PlannedRun>& runs, const std::vector<RunProgress>& progress,
                             int jobs) {
  // what the finished runs cost: per scenario/variant the mean wall time; per
  // scenario the mean sim time; overall the wall per sim second and the share
  // of its timeout a run flies
  std::map<std::string, std::pair<double, int>> group_wall;  // scenario/variant -> (sum, n)
  std::map<std::string, std::pair<double, int>> scenario_sim;  // scenario -> (sum, n)
  double wall_sum = 0.0, sim_sum = 0.0, timeout_share_sum = 0.0;
  int finished = 0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (!progress[i].finished || progress[i].wall_s <= 0.0) continue;
    auto& g = group_wall[runs[i].scenario + "/" + runs[i].variant];
    g.first += progress[i].wall_s;
    ++g.second;
    auto& sc = scenario_sim[runs[i].scenario];
    sc.first += progress[i].sim_s;
    ++sc.second;
    wall_sum += progress[i].wall_s;
    sim_sum += progress[i].sim_s;
    if (runs[i].timeout_s > 0.0) timeout_share_sum += std::min(1.0, progress[i].sim_s / runs[i].timeout_s);
    ++finished;
  }
  const double wall_per_sim = sim_sum > 0.0 ? wall_sum / sim_sum : 0.0;
  const double timeout_share = finished > 0 ? timeout_share_sum / finished : 1.0;
  double left = 0.0;
  for (std::size_t i = 0; i < runs.size(); ++i) {
    if (progress[i].finished) continue;
    const auto g = group_wall.find(runs[i].scenario + "/" + runs[i].variant);
    double expected = 0.0;
    if (g != group_wall.end()) {
      expected = g->second.first / g->second.second;
    } else {
      // a kind not seen yet: its sim time as its scenario's runs flew (else the
      // share of the timeout the finished runs flew), at this binary's rate
      const auto sc = scenario_sim.find(runs[i].scenario);
      const double sim = sc != scenario_sim.end() ? sc->second.first / sc->second.second
                                                  : runs[i].timeout_s * timeout_share;
      expected = sim * wall_per_sim;
    }
    left += std::max(0.0, expected - progress[i].wall_s);
  }
  return left / std::max(jobs, 1);
}

SweepResult RunSweep(const SweepPlan& plan, const SweepOptions& options) {
  std::ostream& os = options.progress ? *options.progress : std::cerr;
  if (options.out_dir.empty()) throw std::invalid_argument("sweep: no output folder (--out)");
  const std::string out = options.out_dir;
  const std::string runs_dir = out + "/runs";
  const std::vector<PlannedRun> runs = ShardRuns(plan.runs, options.shard_index, options.shard_count);
  const int jobs = std::max(1, options.jobs > 0 ? options.jobs : plan.experiment.jobs);

  // the folder, the plan and what runs where
  CheckRunsFolder(runs_dir, options.resume);
  fs::create_directories(runs_dir);
  sim::WriteFileAtomic(out + "/experiment.yaml", config::DumpYaml(plan.experiment));
  sim::WriteFileAtomic(out + "/plan.csv", PlanCsv(plan.runs));
  const std::string started_utc = UtcNow();
  WriteSweepJson(out, plan, options, runs.size(), started_utc, "", 0.0);

  // the runs left to run
  SweepResult result;
  result.total = static_cast<int>(runs.size());
  const std::vector<std::size_t> pending = PendingRuns(runs, runs_dir, options, &result, os);
  os << "sweep " << plan.experiment.name << ": " << runs.size() << " runs";
  if (options.shard_count > 1) {
    os << " (shard " << options.shard_index << "/" << options.shard_count << " of " << plan.runs.size() << ")";
  }
  if (result.skipped > 0) os << ", " << result.skipped << " already finished";
  os << ", " << jobs << " at a time, into " << out << "\n";

  // run them, `jobs` child processes at a time
  const auto t0 = std::chrono::steady_clock::now();
  SweepRuns sweep(plan, runs, runs_dir, options.binary.empty() ? SelfExe() : options.binary, jobs, &result, os);
  sweep.SetPending(pending);
  const int sig = RunPool(pending, jobs,
                          PoolHooks{[&](std::size_t i) { return sweep.Task(i); },
                                    [&](std::size_t i, const PoolExit& e) { sweep.Ended(i, e); },
                                    [&](std::size_t i) { sweep.Stopped(i); }});
  if (sig != 0) {
    throw std::runtime_error("sweep interrupted by " + sim::SignalName(sig) + ": " + std::to_string(sweep.finished()) +
                             " of " + std::to_string(result.total) + " runs finished and kept in " + runs_dir +
                             "; continue with --resume");
  }

  // the end: times, the summary and its table
  result.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  WriteSweepJson(out, plan, options, runs.size(), started_utc, UtcNow(), result.wall_s);
  const std::vector<SummaryRow> rows = WriteSummary(out, runs);
  os << "sweep " << plan.experiment.name << ": " << result.total << " runs (" << result.ran << " run now, "
     << result.skipped << " kept), " << result.failed << " failed, " << FormatDuration(result.wall_s)
     << "; " << out << "/summary.csv\n";
  if (options.print_table) PrintSweepTable(rows, os);
  return result;
}

FolderState InspectSweepFolder(const std::string& dir, const std::vector<PlannedRun>& runs) {
  FolderState st;
  st.runs = static_cast<int>(runs.size());
  for (const PlannedRun& r : runs) {
    const std::string run_dir = dir + "/runs/" + r.id;
    if (fs::exists(run_dir + "/metrics.json")) {
      const auto m = sim::ParseFlatJson(sim::ReadTextFile(run_dir + "/metrics.json"));
      const auto h = m.find("config_hash");
      if (h != m.end() && h->second == r.config_hash) {
        const bool failed = m.count("status") && m.at("status") == "failed";
        if (!failed) {
          ++st.done;
          continue;
        }
        if (KilledFromOutside(run_dir).empty()) {
          ++st.failed;
          continue;
        }
      }
    }
    ++st.missing;
    st.missing_ids.push_back(r.id);
  }
  return st;
}

SweepResult SweepExperiment(const SweepRequest& r, std::ostream& progress) {
  // the plan of every run, then this sweep's folder, shard and pace
  const ExperimentConfig e = LoadExperiment(r.experiment);
  SweepPlan plan = PlanSweep(e, r.experiment, r.sets);
  plan.strict = r.strict;
  SweepOptions so;
  so.out_dir = r.out.empty() ? "results/" + e.name : r.out;
  so.jobs = r.jobs;
  so.resume = r.resume;
  if (!r.shard.empty()) ParseShard(r.shard, &so.shard_index, &so.shard_count);
  so.retry_failed = r.retry_failed;
  if (so.retry_failed && !so.resume) throw OptionError("--retry-failed", "needs --resume");
  so.progress = &progress;
  const SweepResult result = RunSweep(plan, so);
  if (result.failed > 0) {
    progress << "sweep: " << result.failed << " of " << result.total << " runs failed; the reasons are in "
             << so.out_dir << "/runs/<run>/metrics.json (failure_reason) and stderr.txt\n";
  }
  return result;
}

}  // namespace asaa::tools
