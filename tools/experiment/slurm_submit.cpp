#include "tools/experiment/slurm_submit.hpp"

#include <filesystem>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "sim/io/file.hpp"
#include "sim/io/process.hpp"
#include "tools/experiment/experiment.hpp"
#include "tools/experiment/sweep.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

/// Runs argv (searched on PATH), stdout and stderr into *output; its exit
/// status, 127 when it cannot be started, 128 + signal when killed.
int RunCapture(const std::vector<std::string>& argv, std::string* output) {
  sim::Captured c = sim::RunCapture(argv, true);
  *output = std::move(c.output);
  return c.exit_code;
}

std::string Joined(const std::vector<std::string>& argv) {
  std::string s;
  for (const std::string& a : argv) s += (s.empty() ? "" : " ") + a;
  return s;
}

/// Submits with `sbatch --parsable ...`; the job id.
std::string Sbatch(const std::vector<std::string>& args) {
  std::vector<std::string> argv = {"sbatch", "--parsable"};
  argv.insert(argv.end(), args.begin(), args.end());
  std::string out;
  const int rc = RunCapture(argv, &out);
  if (rc != 0) {
    throw std::runtime_error("`" + Joined(argv) + "` failed (exit " + std::to_string(rc) + "): " + out);
  }
  return ParseSbatchJobId(out);
}

/// Copies the running binary to `dst` (through a temporary name and a
/// rename); with `keep_existing` an existing `dst` (an earlier submission's)
/// stays, so that every shard of a sweep comes from one binary: false when
/// it differs from the running one.
bool CopySelf(const std::string& dst, bool keep_existing) {
  const fs::path self = fs::read_symlink("/proc/self/exe");
  if (keep_existing && fs::exists(dst)) return sim::ReadTextFile(dst) == sim::ReadTextFile(self.string());
  const std::string tmp = sim::TempPathFor(dst);
  fs::remove(tmp);
  fs::copy_file(self, tmp);
  fs::permissions(tmp, fs::perms::owner_all | fs::perms::group_read | fs::perms::group_exec |
                           fs::perms::others_read | fs::perms::others_exec);
  sim::MoveIntoPlace(tmp, dst);
  return true;
}

/// Throws when a job of an earlier submission of DIR is still queued or
/// running (and when squeue fails, unless `squeue_optional`).
void CheckNothingQueued(const std::vector<SlurmSubmission>& subs, const std::string& out_dir,
                        bool squeue_optional) {
  std::set<std::string> ids;
  for (const SlurmSubmission& s : subs) {
    if (!s.array_job.empty()) ids.insert(s.array_job);
    if (!s.merge_job.empty()) ids.insert(s.merge_job);
  }
  if (ids.empty()) return;
  std::string out;
  const std::vector<std::string> argv = {"squeue", "--me", "--noheader", "--format=%F"};
  const int rc = RunCapture(argv, &out);
  if (rc != 0) {
    if (squeue_optional) return;
    throw std::runtime_error("`" + Joined(argv) + "` failed (exit " + std::to_string(rc) +
                             "), so it is unknown whether the jobs of the earlier submission still run: " + out);
  }
  std::istringstream in(out);
  std::string id, queued;
  while (in >> id) {
    if (ids.count(id) && queued.find(id) == std::string::npos) queued += (queued.empty() ? "" : ",") + id;
  }
  if (!queued.empty()) {
    throw std::runtime_error("jobs " + queued + " of an earlier submission into " + out_dir +
                             " are still queued or running: wait for them (squeue -j " + queued +
                             ") or cancel them (scancel " + queued + "), then submit again");
  }
}

/// The job's options from the request, checked before anything is read or
/// written; *tasks_given: --tasks, 0 when not given.
SlurmJob CheckedOptions(const SlurmRequest& r, int* tasks_given) {
  SlurmJob job;
  job.cpus_per_task = ParsePositive("--cpus-per-task", r.cpus_per_task, 4096);
  *tasks_given = r.tasks.empty() ? 0 : ParsePositive("--tasks", r.tasks, 1000000);
  if (!r.time_limit.empty()) CheckSlurmTime(r.time_limit);
  if (!r.partition.empty()) CheckSlurmWord("--partition", r.partition);
  for (const std::string& a : r.sbatch_args) {
    if (a.empty() || a[0] != '-' || a.find_first_of("\n\r") != std::string::npos) {
      throw std::invalid_argument("--sbatch-arg: expected one sbatch option such as --account=lab, got \"" + a +
                                  "\"");
    }
  }
  job.partition = r.partition;
  job.time_limit = r.time_limit;
  job.sbatch_args = r.sbatch_args;
  return job;
}

/// DIR as every node names it: absolute, normalized, no trailing slash.
std::string AbsoluteDir(const std::string& dir) {
  std::string out = fs::absolute(dir).lexically_normal().string();
  while (out.size() > 1 && out.back() == '/') out.pop_back();
  return out;
}

/// Sets job->tasks: an earlier submission's shards when DIR holds one (the
/// same plan), else --tasks, else one per run; *subs: DIR's earlier
/// submissions. True when DIR holds a submission to continue; throws when DIR
/// holds another sweep or plan, or --tasks does not fit.
bool ChooseShards(const SlurmRequest& r, const std::string& plan_text, int tasks_given, int runs, SlurmJob* job,
                  std::vector<SlurmSubmission>* subs) {
  const std::string& out = job->out_dir;
  // (a folder only dry-run so far is written anew)
  SlurmRecord previous;
  const bool had_record = ReadSlurmRecord(out, &previous);
  bool resubmit = had_record;
  *subs = ReadSubmissions(out);
  if (resubmit && subs->empty()) {
    resubmit = false;
    for (int k = 1; k <= previous.tasks; ++k) {
      resubmit = resubmit || fs::exists(out + "/shards/" + std::to_string(k) + "/plan.csv");
    }
  }
  if (!had_record && (fs::exists(out + "/runs") || fs::exists(out + "/summary.csv"))) {
    throw std::runtime_error(out + " holds a sweep that `asaa slurm` did not submit: choose another --out");
  }
  if (resubmit) {
    if (!fs::exists(out + "/plan.csv") || sim::ReadTextFile(out + "/plan.csv") != plan_text) {
      throw std::runtime_error(out + " holds a sweep of another plan (" + previous.experiment_path +
                               ", or the experiment changed since): choose another --out");
    }
    if (tasks_given != 0 && tasks_given != previous.tasks) {
      throw std::invalid_argument("--tasks: " + out + " was submitted with --tasks " +
                                  std::to_string(previous.tasks) + " (its shards); expected that, got \"" + r.tasks +
                                  "\"");
    }
    job->tasks = previous.tasks;
  } else {
    job->tasks = tasks_given != 0 ? tasks_given : runs;
  }
  if (job->tasks > runs) {
    throw std::invalid_argument("--tasks: expected at most " + std::to_string(runs) + " (the runs of " +
                                r.experiment + "), got \"" + r.tasks + "\"");
  }
  return resubmit;
}

/// The shards (K) with runs missing, all on a first submission.
std::vector<int> ShardsToRun(const SweepPlan& plan, const SlurmJob& job) {
  std::vector<int> todo;
  for (int k = 1; k <= job.tasks; ++k) {
    const FolderState st =
        InspectSweepFolder(job.out_dir + "/shards/" + std::to_string(k), ShardRuns(plan.runs, k, job.tasks));
    if (st.missing > 0) todo.push_back(k);
  }
  return todo;
}

std::string ArrayPath(const SlurmJob& job) { return job.out_dir + "/slurm/array.sbatch"; }
std::string MergePath(const SlurmJob& job) { return job.out_dir + "/slurm/merge.sbatch"; }

/// DIR's files: the binary, the plan, the two scripts, the record; false
/// when DIR/slurm/asaa (kept from an earlier submission) differs from this binary.
bool WriteSlurmFolder(const SlurmJob& job, const std::string& plan_text, bool resubmit) {
  const std::string& out = job.out_dir;
  fs::create_directories(out + "/slurm/logs");
  fs::create_directories(out + "/shards");
  const bool same_binary = CopySelf(job.binary, resubmit);
  sim::WriteFileAtomic(out + "/plan.csv", plan_text);
  sim::WriteFileAtomic(ArrayPath(job), ArraySbatch(job));
  sim::WriteFileAtomic(MergePath(job), MergeSbatch(job));
  sim::WriteFileAtomic(out + "/slurm/slurm.json",
                       SlurmRecordJson(SlurmRecord{job.experiment_path, job.experiment_name, job.workdir, job.tasks,
                                                   job.cpus_per_task}));
  return same_binary;
}

/// The dry run: both scripts and the commands that would submit them.
void PrintDryRun(const SlurmJob& job, const std::vector<std::string>& array_args, bool any_shard,
                 std::ostream& os) {
  os << "\n==> " << ArrayPath(job) << " <==\n" << sim::ReadTextFile(ArrayPath(job));
  os << "\n==> " << MergePath(job) << " <==\n" << sim::ReadTextFile(MergePath(job));
  os << "\ndry run, nothing submitted; to submit by hand:\n";
  if (any_shard) os << "  sbatch " << Joined(array_args) << "\n";
  os << "  sbatch " << (any_shard ? "--dependency=afterany:<array job id> " : "") << MergePath(job) << "\n";
}

/// sbatch of the array (when a shard has runs missing), then of the merge
/// job after it; the submission, appended to DIR/slurm/submissions.csv (the
/// array too when the merge job's sbatch fails).
SlurmSubmission SubmitJobs(const SlurmJob& job, const std::vector<std::string>& array_args,
                           const std::string& todo_list) {
  SlurmSubmission sub;
  sub.time_utc = UtcNow();
  std::vector<std::string> merge_args;
  if (!todo_list.empty()) {
    sub.array_job = Sbatch(array_args);
    sub.array_tasks = todo_list;
    merge_args.push_back("--dependency=afterany:" + sub.array_job);
  }
  merge_args.push_back(MergePath(job));
  try {
    sub.merge_job = Sbatch(merge_args);
  } catch (const std::exception&) {
    AppendSubmission(job.out_dir, sub);  // the array is queued: record it
    throw;
  }
  AppendSubmission(job.out_dir, sub);
  return sub;
}

/// The submitted jobs and how to follow them.
void PrintSubmitted(const SlurmSubmission& sub, const std::string& out, std::ostream& os) {
  const std::string ids = sub.array_job.empty() ? sub.merge_job : sub.array_job + "," + sub.merge_job;
  if (!sub.array_job.empty()) os << "array job " << sub.array_job << " (tasks " << sub.array_tasks << ")\n";
  os << "merge job " << sub.merge_job << " (merge + report, after the array ends)\n";
  os << "watch:   squeue -j " << ids << "\n";
  os << "         sacct -j " << ids << " --format=JobID,JobName,State,Elapsed,ExitCode\n";
  os << "         tools/asaa slurm status " << out << "   (from the files; also after the jobs left squeue)\n";
  os << "logs:    " << out << "/slurm/logs/\n";
  os << "result:  " << out << "/summary.csv and " << out << "/summary.md\n";
  os << "resume:  the same command again, once the jobs have left the queue, submits only the shards with runs missing\n";
}

}  // namespace

SlurmSubmitResult SubmitSlurm(const SlurmRequest& r, std::ostream& os) {
  SlurmSubmitResult res;
  SlurmJob& job = res.job;

  // the options, before anything is read or written
  int tasks_given = 0;
  job = CheckedOptions(r, &tasks_given);

  // the plan, checked whole here (a bad experiment fails before any job is queued)
  const ExperimentConfig e = LoadExperiment(r.experiment);
  const SweepPlan plan = PlanSweep(e, r.experiment);
  const int runs = static_cast<int>(plan.runs.size());
  const std::string out = AbsoluteDir(r.out);
  job.experiment_name = e.name;
  job.experiment_path = r.experiment;
  job.workdir = fs::current_path().string();
  job.out_dir = out;
  job.binary = out + "/slurm/asaa";
  CheckSlurmWord("--out", out);
  CheckSlurmWord("the working folder", job.workdir);
  CheckSlurmWord("experiment", r.experiment);

  // an earlier submission into DIR: the same plan and shards, only what is missing
  const std::string plan_text = PlanCsv(plan.runs);
  std::vector<SlurmSubmission> subs;
  const bool resubmit = ChooseShards(r, plan_text, tasks_given, runs, &job, &subs);
  CheckNothingQueued(subs, out, r.dry_run);

  // the shards with runs missing (all on a first submission), then the files
  res.shards = ShardsToRun(plan, job);
  const bool same_binary = WriteSlurmFolder(job, plan_text, resubmit);

  // what will run
  os << "slurm " << e.name << ": " << runs << " runs in " << job.tasks << " shards of " << job.cpus_per_task
     << " CPU" << (job.cpus_per_task > 1 ? "s" : "") << ", into " << out << "\n";
  if (!same_binary) {
    os << "note: " << job.binary << " (the binary of the first submission) differs from this build; the "
       << "tasks run it, so that every shard comes from one binary (for the new build, choose another --out)\n";
  }
  const std::string todo_list = ArrayIndexList(res.shards);
  const bool all = static_cast<int>(res.shards.size()) == job.tasks;
  if (res.shards.empty()) {
    os << "every shard is complete: only the merge + report job is needed\n";
  } else if (!all) {
    os << "shards " << todo_list << " have runs without a result; the others are complete\n";
  }
  std::vector<std::string> array_args;
  if (!all && !res.shards.empty()) array_args.push_back("--array=" + todo_list);
  array_args.push_back(ArrayPath(job));

  // a dry run ends with the scripts; else both jobs go to the queue
  if (r.dry_run) {
    PrintDryRun(job, array_args, !res.shards.empty(), os);
    return res;
  }
  res.submission = SubmitJobs(job, array_args, res.shards.empty() ? "" : todo_list);
  res.submitted = true;
  PrintSubmitted(res.submission, out, os);
  return res;
}

}  // namespace asaa::tools
