// `asaa slurm EXPERIMENT.yaml --out DIR [--tasks N] [--cpus-per-task C]
// [--partition P] [--time HH:MM:SS] [--sbatch-arg ARG ...] [--dry-run]` and
// `asaa slurm status DIR`: a sweep as a Slurm array job, one task per shard,
// then a merge + report job (see tools/experiment/slurm.hpp for the folder layout).

#include <cerrno>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <iostream>
#include <memory>
#include <set>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "sim/io/file.hpp"
#include "sim/io/process.hpp"
#include "tools/cli/commands.hpp"
#include "tools/experiment/slurm.hpp"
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

void AddStatusCommand(CLI::App* slurm) {
  auto dir = std::make_shared<std::string>();
  CLI::App* cmd = slurm->add_subcommand(
      "status", "Runs done, failed and missing per shard of a Slurm sweep folder, from its files alone");
  cmd->add_option("dir", *dir, "The --out folder of `asaa slurm`")->required();
  cmd->callback([dir] { PrintSlurmStatus(fs::path(*dir).lexically_normal().string(), std::cout); });
}

}  // namespace

void AddSlurmCommand(CLI::App& app) {
  struct Options {
    std::string experiment;
    std::string out;
    std::string tasks;
    std::string cpus = "1";
    std::string partition;
    std::string time;
    std::vector<std::string> sbatch_args;
    bool dry_run = false;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "slurm",
      "Submit a sweep to Slurm as an array job (task K runs shard K/N) and a merge + report job; "
      "again after tasks died: only the shards with runs missing");
  cmd->add_option("experiment", opt->experiment, "Experiment file (experiments/*.yaml)");
  cmd->add_option("--out", opt->out, "The sweep folder, on a filesystem every node sees");
  cmd->add_option("--tasks", opt->tasks,
                  "Array tasks N, one shard each (default: the earlier submission's, else one per run)");
  cmd->add_option("--cpus-per-task", opt->cpus, "CPUs per task C: each task runs C runs at a time (default 1)");
  cmd->add_option("--partition", opt->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", opt->time, "Time limit of each task, HH:MM:SS (default: the partition's)");
  cmd->add_option("--sbatch-arg", opt->sbatch_args,
                  "An extra sbatch option for both jobs, as in an #SBATCH line (repeatable), e.g. --sbatch-arg=--account=lab");
  cmd->add_flag("--dry-run", opt->dry_run, "Write and print the scripts, submit nothing");
  AddStatusCommand(cmd);
  cmd->callback([opt, cmd] {
    if (cmd->got_subcommand("status")) return;
    if (opt->experiment.empty()) {
      throw CLI::ValidationError("experiment", "expected an experiment file, e.g. experiments/ci.yaml (or `slurm status DIR`)");
    }
    if (opt->out.empty()) throw CLI::ValidationError("--out", "expected the sweep folder, e.g. --out results/ci-slurm");

    // the options, before anything is read or written
    SlurmJob job;
    job.cpus_per_task = ParsePositive("--cpus-per-task", opt->cpus, 4096);
    const int tasks_given = opt->tasks.empty() ? 0 : ParsePositive("--tasks", opt->tasks, 1000000);
    if (!opt->time.empty()) CheckSlurmTime(opt->time);
    if (!opt->partition.empty()) CheckSlurmWord("--partition", opt->partition);
    for (const std::string& a : opt->sbatch_args) {
      if (a.empty() || a[0] != '-' || a.find_first_of("\n\r") != std::string::npos) {
        throw std::invalid_argument("--sbatch-arg: expected one sbatch option such as --account=lab, got \"" + a +
                                    "\"");
      }
    }
    job.partition = opt->partition;
    job.time_limit = opt->time;
    job.sbatch_args = opt->sbatch_args;

    // the plan, checked whole here (a bad experiment fails before any job is queued)
    const ExperimentConfig e = LoadExperiment(opt->experiment);
    const SweepPlan plan = PlanSweep(e, opt->experiment);
    const int runs = static_cast<int>(plan.runs.size());
    std::string out = fs::absolute(opt->out).lexically_normal().string();
    while (out.size() > 1 && out.back() == '/') out.pop_back();
    job.experiment_name = e.name;
    job.experiment_path = opt->experiment;
    job.workdir = fs::current_path().string();
    job.out_dir = out;
    job.binary = out + "/slurm/asaa";
    CheckSlurmWord("--out", out);
    CheckSlurmWord("the working folder", job.workdir);
    CheckSlurmWord("experiment", opt->experiment);

    // an earlier submission into DIR: the same plan and shards, only what is missing
    const std::string plan_text = PlanCsv(plan.runs);
    // (a folder only dry-run so far is written anew)
    SlurmRecord previous;
    const bool had_record = ReadSlurmRecord(out, &previous);
    bool resubmit = had_record;
    const std::vector<SlurmSubmission> subs = ReadSubmissions(out);
    if (resubmit && subs.empty()) {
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
                                    std::to_string(previous.tasks) + " (its shards); expected that, got \"" +
                                    opt->tasks + "\"");
      }
      job.tasks = previous.tasks;
    } else {
      job.tasks = tasks_given != 0 ? tasks_given : runs;
    }
    if (job.tasks > runs) {
      throw std::invalid_argument("--tasks: expected at most " + std::to_string(runs) + " (the runs of " +
                                  opt->experiment + "), got \"" + opt->tasks + "\"");
    }
    CheckNothingQueued(subs, out, opt->dry_run);

    // the shards with runs missing (all on a first submission)
    std::vector<int> todo;
    for (int k = 1; k <= job.tasks; ++k) {
      const FolderState st =
          InspectSweepFolder(out + "/shards/" + std::to_string(k), ShardRuns(plan.runs, k, job.tasks));
      if (st.missing > 0) todo.push_back(k);
    }

    // the files: binary, plan, scripts, record
    fs::create_directories(out + "/slurm/logs");
    fs::create_directories(out + "/shards");
    const bool same_binary = CopySelf(job.binary, resubmit);
    sim::WriteFileAtomic(out + "/plan.csv", plan_text);
    const std::string array_path = out + "/slurm/array.sbatch", merge_path = out + "/slurm/merge.sbatch";
    sim::WriteFileAtomic(array_path, ArraySbatch(job));
    sim::WriteFileAtomic(merge_path, MergeSbatch(job));
    sim::WriteFileAtomic(out + "/slurm/slurm.json",
                         SlurmRecordJson(SlurmRecord{job.experiment_path, job.experiment_name, job.workdir,
                                                     job.tasks, job.cpus_per_task}));

    std::ostream& os = std::cout;
    os << "slurm " << e.name << ": " << runs << " runs in " << job.tasks << " shards of " << job.cpus_per_task
       << " CPU" << (job.cpus_per_task > 1 ? "s" : "") << ", into " << out << "\n";
    if (!same_binary) {
      os << "note: " << job.binary << " (the binary of the first submission) differs from this build; the "
         << "tasks run it, so that every shard comes from one binary (for the new build, choose another --out)\n";
    }
    const std::string todo_list = ArrayIndexList(todo);
    const bool all = static_cast<int>(todo.size()) == job.tasks;
    if (todo.empty()) {
      os << "every shard is complete: only the merge + report job is needed\n";
    } else if (!all) {
      os << "shards " << todo_list << " have runs without a result; the others are complete\n";
    }
    std::vector<std::string> array_args;
    if (!all && !todo.empty()) array_args.push_back("--array=" + todo_list);
    array_args.push_back(array_path);
    if (opt->dry_run) {
      os << "\n==> " << array_path << " <==\n" << sim::ReadTextFile(array_path);
      os << "\n==> " << merge_path << " <==\n" << sim::ReadTextFile(merge_path);
      os << "\ndry run, nothing submitted; to submit by hand:\n";
      if (!todo.empty()) os << "  sbatch " << Joined(array_args) << "\n";
      os << "  sbatch " << (todo.empty() ? "" : "--dependency=afterany:<array job id> ") << merge_path << "\n";
      return;
    }

    SlurmSubmission sub;
    sub.time_utc = UtcNow();
    std::vector<std::string> merge_args;
    if (!todo.empty()) {
      sub.array_job = Sbatch(array_args);
      sub.array_tasks = todo_list;
      merge_args.push_back("--dependency=afterany:" + sub.array_job);
    }
    merge_args.push_back(merge_path);
    try {
      sub.merge_job = Sbatch(merge_args);
    } catch (const std::exception&) {
      AppendSubmission(out, sub);  // the array is queued: record it
      throw;
    }
    AppendSubmission(out, sub);
    const std::string ids = sub.array_job.empty() ? sub.merge_job : sub.array_job + "," + sub.merge_job;
    if (!sub.array_job.empty()) os << "array job " << sub.array_job << " (tasks " << todo_list << ")\n";
    os << "merge job " << sub.merge_job << " (merge + report, after the array ends)\n";
    os << "watch:   squeue -j " << ids << "\n";
    os << "         sacct -j " << ids << " --format=JobID,JobName,State,Elapsed,ExitCode\n";
    os << "         tools/asaa slurm status " << out << "   (from the files; also after the jobs left squeue)\n";
    os << "logs:    " << out << "/slurm/logs/\n";
    os << "result:  " << out << "/summary.csv and " << out << "/summary.md\n";
    os << "resume:  the same command again, once the jobs have left the queue, submits only the shards with runs missing\n";
  });
}

}  // namespace asaa::tools
