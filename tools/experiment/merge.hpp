#pragma once
// The merge of shard folders (`asaa merge`, the last job of `asaa slurm`)
// into one sweep folder with one summary over the whole plan.

#include <iosfwd>
#include <string>
#include <vector>

namespace asaa::tools {

struct MergeResult {
  int total = 0;    // planned runs
  int missing = 0;  // planned runs with a result in no shard (rows with status "missing")
};

/// Joins shard folders into out_dir (copies the run folders that are new or
/// changed, writes summary.csv over the whole plan, a planned run found in no
/// shard as a row with status "missing"); throws when the shards disagree on
/// the plan. With `plan_path` (the plan of `asaa slurm`) the plan comes from
/// that file and a shard folder without plan.csv (its task never started)
/// adds nothing.
MergeResult MergeSweeps(const std::string& out_dir, const std::vector<std::string>& shard_dirs,
                        std::ostream& os, const std::string& plan_path = "");

}  // namespace asaa::tools
