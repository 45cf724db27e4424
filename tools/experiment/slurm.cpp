#include "tools/experiment/slurm.hpp"

#include <cctype>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <stdexcept>

#include "sim/io/file.hpp"
#include "sim/io/json.hpp"
#include "tools/experiment/csv.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

/// `s` as one bash word: as it is when it needs no quotes, else in single
/// quotes ('\'' for a quote inside).
std::string ShellQuote(const std::string& s) {
  if (!s.empty() && s.find_first_not_of("abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789_./=:,+-@%") ==
                        std::string::npos) {
    return s;
  }
  std::string out = "'";
  for (char c : s) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  return out + "'";
}

/// The `#SBATCH` lines both scripts share: partition, time, extra options.
std::string CommonDirectives(const SlurmJob& job) {
  std::string s;
  s += "#SBATCH --chdir=" + job.workdir + "\n";
  if (!job.partition.empty()) s += "#SBATCH --partition=" + job.partition + "\n";
  if (!job.time_limit.empty()) s += "#SBATCH --time=" + job.time_limit + "\n";
  for (const std::string& a : job.sbatch_args) s += "#SBATCH " + a + "\n";
  return s;
}

const char kSubmissionsHeader[] = "time_utc,array_job,array_tasks,merge_job";

}  // namespace

std::string ArraySbatch(const SlurmJob& job) {
  const std::string n = std::to_string(job.tasks);
  const std::string c = std::to_string(job.cpus_per_task);
  std::string s = "#!/bin/bash\n";
  s += "# Sweep \"" + job.experiment_name + "\" as a Slurm array (written by `asaa slurm`): task K of " + n +
       "\n# runs shard K/" + n + " with the binary built at submission (" + c + " at a time) into\n# " +
       job.out_dir + "/shards/K; `asaa slurm` again finishes a task that ended early\n" +
       "# (--resume keeps the runs it completed).\n";
  s += "#SBATCH --job-name=asaa-" + job.experiment_name + "\n";
  s += "#SBATCH --array=1-" + n + "\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=" + c + "\n";
  s += "#SBATCH --output=" + job.out_dir + "/slurm/logs/array-%A_%a.out\n";
  s += CommonDirectives(job);
  s += "set -euo pipefail\n";
  s += "k=$SLURM_ARRAY_TASK_ID\n";
  s += "exec " + ShellQuote(job.binary) + " sweep " + ShellQuote(job.experiment_path) + " --shard \"$k/" + n +
       "\" --jobs " + c + " \\\n  --out " + ShellQuote(job.out_dir + "/shards") + "/\"$k\" --resume\n";
  return s;
}

std::string MergeSbatch(const SlurmJob& job) {
  std::string s = "#!/bin/bash\n";
  s += "# Merges the " + std::to_string(job.tasks) + " shards of sweep \"" + job.experiment_name +
       "\" into " + job.out_dir + " and writes\n# the report (written by `asaa slurm`, submitted with " +
       "--dependency=afterany on the array):\n# a run in no shard is a summary.csv row with status " +
       "\"missing\", and the job exits 1.\n";
  s += "#SBATCH --job-name=asaa-" + job.experiment_name + "-merge\n";
  s += "#SBATCH --ntasks=1\n";
  s += "#SBATCH --cpus-per-task=1\n";
  s += "#SBATCH --output=" + job.out_dir + "/slurm/logs/merge-%j.out\n";
  s += CommonDirectives(job);
  s += "set -uo pipefail\n";
  s += "out=" + ShellQuote(job.out_dir) + "\n";
  s += "shards=()\n";
  s += "for ((k = 1; k <= " + std::to_string(job.tasks) + "; ++k)); do shards+=(\"$out/shards/$k\"); done\n";
  s += ShellQuote(job.binary) + " merge --out \"$out\" --plan \"$out/plan.csv\" \"${shards[@]}\"\n";
  s += "merged=$?\n";
  s += ShellQuote(job.binary) + " report \"$out\" || exit\n";
  s += "exit $merged\n";
  return s;
}

void CheckSlurmTime(const std::string& text) {
  // HH:MM:SS: hours any number of digits (at least one), minutes and seconds two digits below 60
  bool ok = false;
  const std::size_t a = text.find(':');
  const std::size_t b = a == std::string::npos ? a : text.find(':', a + 1);
  if (a != std::string::npos && b != std::string::npos && a > 0 && b == a + 3 && text.size() == b + 3) {
    ok = true;
    for (std::size_t i = 0; i < text.size(); ++i) {
      if (i != a && i != b && !std::isdigit(static_cast<unsigned char>(text[i]))) ok = false;
    }
    ok = ok && std::stoi(text.substr(a + 1, 2)) < 60 && std::stoi(text.substr(b + 1, 2)) < 60 &&
         text.find_first_not_of("0:") != std::string::npos;
  }
  if (!ok) {
    throw std::invalid_argument("--time: expected HH:MM:SS above zero with minutes and seconds below 60 "
                                "(e.g. 02:00:00), got \"" + text + "\"");
  }
}

void CheckSlurmWord(const std::string& key, const std::string& text) {
  bool ok = !text.empty();
  for (char c : text) {
    if (std::isspace(static_cast<unsigned char>(c)) || c == '"' || c == '\'' || c == '\\') ok = false;
  }
  if (!ok) {
    throw std::invalid_argument(key + ": expected a non-empty word without spaces, quotes or backslashes " +
                                "(it goes into an #SBATCH line), got \"" + text + "\"");
  }
}

int ParsePositive(const std::string& key, const std::string& text, int max) {
  bool ok = !text.empty() && text.size() <= 9;
  for (char c : text) ok = ok && std::isdigit(static_cast<unsigned char>(c));
  const int v = ok ? std::stoi(text) : 0;
  if (!ok || v < 1 || v > max) {
    throw std::invalid_argument(key + ": expected an integer in [1, " + std::to_string(max) + "], got \"" + text +
                                "\"");
  }
  return v;
}

std::string ParseSbatchJobId(const std::string& output) {
  // the last non-empty line: "<id>" or "<id>;<cluster>"
  std::string line, last;
  for (char c : output + "\n") {
    if (c == '\n') {
      if (!line.empty()) last = line;
      line.clear();
    } else if (c != '\r') {
      line += c;
    }
  }
  const std::string id = last.substr(0, last.find(';'));
  if (id.empty() || id.find_first_not_of("0123456789") != std::string::npos) {
    throw std::runtime_error("sbatch: expected a job id, got \"" + output + "\"");
  }
  return id;
}

std::string SlurmRecordJson(const SlurmRecord& r) {
  return sim::JsonObject()
      .String("experiment", r.experiment_path)
      .String("experiment_name", r.experiment_name)
      .String("workdir", r.workdir)
      .Integer("tasks", r.tasks)
      .Integer("cpus_per_task", r.cpus_per_task)
      .Lines();
}

bool ReadSlurmRecord(const std::string& dir, SlurmRecord* r) {
  const std::string path = dir + "/slurm/slurm.json";
  if (!fs::exists(path)) return false;
  const auto m = sim::ParseFlatJson(sim::ReadTextFile(path));
  auto get = [&](const char* key) {
    const auto it = m.find(key);
    if (it == m.end()) throw std::runtime_error(path + ": no \"" + std::string(key) + "\"");
    return it->second;
  };
  r->experiment_path = get("experiment");
  r->experiment_name = get("experiment_name");
  r->workdir = get("workdir");
  r->tasks = std::atoi(get("tasks").c_str());
  r->cpus_per_task = std::atoi(get("cpus_per_task").c_str());
  if (r->tasks < 1) throw std::runtime_error(path + ": tasks: expected an integer >= 1");
  return true;
}

std::vector<SlurmSubmission> ReadSubmissions(const std::string& dir) {
  const std::string path = dir + "/slurm/submissions.csv";
  std::vector<SlurmSubmission> out;
  if (!fs::exists(path)) return out;
  const auto rows = ParseCsv(sim::ReadTextFile(path));
  for (std::size_t i = 1; i < rows.size(); ++i) {
    if (rows[i].size() != 4) throw std::runtime_error(path + ":" + std::to_string(i + 1) + ": expected 4 fields");
    out.push_back(SlurmSubmission{rows[i][0], rows[i][1], rows[i][2], rows[i][3]});
  }
  return out;
}

void AppendSubmission(const std::string& dir, const SlurmSubmission& s) {
  const std::string path = dir + "/slurm/submissions.csv";
  std::string text = fs::exists(path) ? sim::ReadTextFile(path) : std::string(kSubmissionsHeader) + "\n";
  text += s.time_utc + "," + s.array_job + "," + CsvField(s.array_tasks) + "," + s.merge_job + "\n";
  sim::WriteFileAtomic(path, text);
}

std::string ArrayIndexList(const std::vector<int>& tasks) {
  std::string s;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    s += (s.empty() ? "" : ",") + std::to_string(tasks[i]);
    if (j > i) s += "-" + std::to_string(tasks[j]);
    i = j + 1;
  }
  return s;
}

std::vector<ShardState> SlurmShardStates(const std::string& dir) {
  SlurmRecord rec;
  if (!ReadSlurmRecord(dir, &rec)) {
    throw std::runtime_error(dir + ": not a Slurm sweep folder (no slurm/slurm.json; `asaa slurm` writes it)");
  }
  const std::vector<PlannedRun> runs = ReadPlanCsv(dir + "/plan.csv");
  std::vector<ShardState> out;
  for (int k = 1; k <= rec.tasks; ++k) {
    ShardState s;
    s.shard = k;
    const std::string shard_dir = dir + "/shards/" + std::to_string(k);
    s.started = fs::exists(shard_dir + "/plan.csv");
    s.state = InspectSweepFolder(shard_dir, ShardRuns(runs, k, rec.tasks));
    out.push_back(s);
  }
  return out;
}

void PrintSlurmStatus(const std::string& dir, std::ostream& os) {
  SlurmRecord rec;
  if (!ReadSlurmRecord(dir, &rec)) {
    throw std::runtime_error(dir + ": not a Slurm sweep folder (no slurm/slurm.json; `asaa slurm` writes it)");
  }
  const std::vector<ShardState> shards = SlurmShardStates(dir);
  int runs = 0, done = 0, failed = 0, missing = 0;
  for (const ShardState& s : shards) {
    runs += s.state.runs;
    done += s.state.done;
    failed += s.state.failed;
    missing += s.state.missing;
  }
  os << "sweep " << rec.experiment_name << " (" << rec.experiment_path << "): " << runs << " runs in "
     << rec.tasks << " shards, " << dir << "\n";
  char line[160];
  std::snprintf(line, sizeof(line), "%5s %5s %5s %6s %7s\n", "shard", "runs", "done", "failed", "missing");
  os << line;
  for (const ShardState& s : shards) {
    std::snprintf(line, sizeof(line), "%5d %5d %5d %6d %7d%s\n", s.shard, s.state.runs, s.state.done,
                  s.state.failed, s.state.missing, s.started ? "" : "  (not started)");
    os << line;
  }
  std::snprintf(line, sizeof(line), "%5s %5d %5d %6d %7d\n", "all", runs, done, failed, missing);
  os << line;

  // the merged summary, when a merge has run
  const std::string summary = dir + "/summary.csv";
  if (fs::exists(summary)) {
    const std::vector<SummaryRow> rows = ReadSummary(summary);
    int rows_missing = 0, rows_failed = 0;
    for (const SummaryRow& r : rows) {
      rows_missing += r.Missing() ? 1 : 0;
      rows_failed += r.Failed() && !r.Missing() ? 1 : 0;
    }
    os << "merged: " << summary << ": " << rows.size() << " rows, " << rows_failed << " failed, " << rows_missing
       << " missing";
    if (fs::exists(dir + "/summary.md")) os << "; report " << dir << "/summary.md";
    os << "\n";
  } else {
    os << "merged: not yet (" << summary << " does not exist)\n";
  }
  const std::vector<SlurmSubmission> subs = ReadSubmissions(dir);
  for (const SlurmSubmission& s : subs) {
    os << "submitted " << s.time_utc << ": array job "
       << (s.array_job.empty() ? "none" : s.array_job + " tasks " + s.array_tasks) << ", merge job " << s.merge_job
       << "\n";
  }
  if (missing > 0) {
    std::vector<int> todo;
    for (const ShardState& s : shards) {
      if (s.state.missing > 0) todo.push_back(s.shard);
    }
    os << "shards " << ArrayIndexList(todo) << " have runs without a result: once their jobs have left the "
       << "queue, `tools/asaa slurm " << rec.experiment_path << " --out " << dir
       << "` submits only those again\n";
  }
}

}  // namespace asaa::tools
