#include "tools/experiment/merge.hpp"

#include <filesystem>
#include <ostream>
#include <stdexcept>

#include "sim/io/file.hpp"
#include "tools/experiment/experiment.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

namespace fs = std::filesystem;

namespace {

// the shard folders that take part: the ones whose plan.csv is plan_text
// (with an explicit plan, a shard without plan.csv has not started and is
// left out); throws when a shard's plan differs
std::vector<std::string> AgreeingShards(const std::vector<std::string>& shard_dirs, const std::string& plan_text,
                                        const std::string& plan_file, bool explicit_plan, std::ostream& os) {
  std::vector<std::string> shards;
  for (const std::string& d : shard_dirs) {
    if (explicit_plan && !fs::exists(d + "/plan.csv")) {
      os << "merge: " << d << " has no plan.csv (its task has not started): its runs have no result\n";
      continue;
    }
    if (sim::ReadTextFile(d + "/plan.csv") != plan_text) {
      throw std::runtime_error("merge: " + d + "/plan.csv differs from " + plan_file +
                               ": the shards come from different experiments or overrides");
    }
    shards.push_back(d);
  }
  return shards;
}

// copies the run from the shard that holds it, when it is new here or
// changed (a run redone by a resume); false when no shard holds it
bool CopyRun(const std::string& out_dir, const std::vector<std::string>& shards, const PlannedRun& r,
             int* copied) {
  const std::string dst = out_dir + "/runs/" + r.id;
  for (const std::string& d : shards) {
    const std::string src = d + "/runs/" + r.id;
    if (!fs::exists(src + "/metrics.json")) continue;
    if (fs::exists(dst + "/metrics.json") &&
        sim::ReadTextFile(dst + "/metrics.json") == sim::ReadTextFile(src + "/metrics.json")) {
      return true;
    }
    const std::string tmp = sim::TempPathFor(dst);
    fs::remove_all(tmp);
    fs::copy(src, tmp, fs::copy_options::recursive);
    sim::MoveIntoPlace(tmp, dst);
    ++*copied;
    return true;
  }
  return false;
}

void ReportMissing(const std::vector<std::string>& missing, std::size_t runs, std::ostream& os) {
  if (missing.empty()) return;
  std::string list;
  for (std::size_t i = 0; i < missing.size() && i < 5; ++i) list += (i ? ", " : "") + missing[i];
  if (missing.size() > 5) list += ", ...";
  os << "merge: " << missing.size() << " of " << runs << " runs are in no shard (" << list
     << "): summary.csv lists them with status \"missing\"; finish their shards with `asaa sweep "
        "EXPERIMENT --shard K/N --out SHARD --resume` (or `asaa slurm` again) and merge again\n";
}

}  // namespace

MergeResult MergeSweeps(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                        std::ostream& os, const std::string& plan_path) {
  if (shard_dirs.empty()) throw std::invalid_argument("merge: no shard folders given");
  // the plan: --plan, else the first shard's; every shard that has one must agree
  const std::string plan_file = plan_path.empty() ? shard_dirs[0] + "/plan.csv" : plan_path;
  const std::string plan_text = sim::ReadTextFile(plan_file);
  const std::vector<std::string> shards = AgreeingShards(shard_dirs, plan_text, plan_file, !plan_path.empty(), os);
  const std::vector<PlannedRun> runs = ReadPlanCsv(plan_file);
  fs::create_directories(out_dir + "/runs");
  std::vector<std::string> missing;
  int copied = 0;
  for (const PlannedRun& r : runs) {
    // a run an earlier merge copied stays
    if (!CopyRun(out_dir, shards, r, &copied) && !fs::exists(out_dir + "/runs/" + r.id + "/metrics.json")) {
      missing.push_back(r.id);
    }
  }
  sim::WriteFileAtomic(out_dir + "/plan.csv", plan_text);
  for (const std::string& d : shards) {
    if (!fs::exists(d + "/experiment.yaml")) continue;
    sim::WriteFileAtomic(out_dir + "/experiment.yaml", sim::ReadTextFile(d + "/experiment.yaml"));
    break;
  }
  const std::vector<SummaryRow> rows = WriteSummary(out_dir, runs);
  os << "merge: " << runs.size() << " runs from " << shards.size() << " of " << shard_dirs.size()
     << " shard folders into " << out_dir << "/summary.csv (" << copied << " copied now)\n";
  ReportMissing(missing, runs.size(), os);
  PrintSweepTable(rows, os);
  return MergeResult{static_cast<int>(runs.size()), static_cast<int>(missing.size())};
}

}  // namespace asaa::tools
