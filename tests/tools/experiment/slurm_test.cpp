// tools/slurm: the two batch scripts say what the issue asks (an array of N
// tasks, each a resumable shard run by the built binary, never a build; a
// merge + report), options are checked with messages naming the key, task
// lists are Slurm's --array syntax, and a shard folder's state is read from
// its files (done, failed, missing) the way `sweep --resume` sees it.

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/experiment/slurm.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;
using ::testing::Not;

SlurmJob Job() {
  SlurmJob j;
  j.experiment_name = "ci";
  j.experiment_path = "experiments/ci.yaml";
  j.workdir = "/src/asaa";
  j.out_dir = "/shared/ci";
  j.binary = "/shared/ci/slurm/asaa";
  j.tasks = 3;
  j.cpus_per_task = 2;
  return j;
}

TEST(SlurmScripts, ArrayRunsOneResumableShardPerTaskWithTheBuiltBinary) {
  SlurmJob j = Job();
  j.partition = "batch";
  j.time_limit = "01:30:00";
  j.sbatch_args = {"--account=lab", "--mem=4G"};
  const std::string s = ArraySbatch(j);
  EXPECT_EQ(s.rfind("#!/bin/bash\n", 0), 0u);
  EXPECT_THAT(s, HasSubstr("#SBATCH --array=1-3\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --cpus-per-task=2\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --chdir=/src/asaa\n"));
  EXPECT_THAT(s, HasSubstr("#SBATCH --partition=batch\n#SBATCH --time=01:30:00\n"
                           "#SBATCH --account=lab\n#SBATCH --mem=4G\n"));
  EXPECT_THAT(s, HasSubstr("exec /shared/ci/slurm/asaa sweep experiments/ci.yaml --shard \"$k/3\" --jobs 2"));
  EXPECT_THAT(s, HasSubstr("--out /shared/ci/shards/\"$k\" --resume\n"));
  EXPECT_THAT(s, Not(HasSubstr("tools/asaa")));  // never a build on a node
  EXPECT_THAT(s, Not(HasSubstr("tools/build")));
}

TEST(SlurmScripts, MergeJoinsEveryShardAgainstThePlanThenReports) {
  const std::string s = MergeSbatch(Job());
  EXPECT_THAT(s, HasSubstr("for ((k = 1; k <= 3; ++k))"));
  EXPECT_THAT(s, HasSubstr("/shared/ci/slurm/asaa merge --out \"$out\" --plan \"$out/plan.csv\" \"${shards[@]}\""));
  EXPECT_THAT(s, HasSubstr("/shared/ci/slurm/asaa report \"$out\""));
  EXPECT_THAT(s, Not(HasSubstr("--array")));
}

TEST(SlurmScripts, PathsThatNeedQuotesAreQuoted) {
  SlurmJob j = Job();
  j.experiment_path = "experiments/it's.yaml";
  EXPECT_THAT(ArraySbatch(j), HasSubstr("sweep 'experiments/it'\\''s.yaml' --shard"));
}

TEST(SlurmOptions, TimeIsHoursMinutesSeconds) {
  for (const char* ok : {"00:00:01", "02:00:00", "100:59:59"}) EXPECT_NO_THROW(CheckSlurmTime(ok)) << ok;
  for (const char* bad : {"", "2h", "1:00", "01:60:00", "01:00:60", "00:00:00", "1-00:00:00", "aa:bb:cc", "01:5:00"}) {
    try {
      CheckSlurmTime(bad);
      ADD_FAILURE() << "accepted " << bad;
    } catch (const std::invalid_argument& e) {
      EXPECT_THAT(e.what(), HasSubstr("--time: expected HH:MM:SS"));
      EXPECT_THAT(e.what(), HasSubstr(std::string("got \"") + bad + "\""));
    }
  }
}

TEST(SlurmOptions, PositiveIntegersAndWords) {
  EXPECT_EQ(ParsePositive("--tasks", "4", 100), 4);
  for (const char* bad : {"0", "-1", "", "1e3", "4x", "101", "99999999999"}) {
    EXPECT_THROW(ParsePositive("--tasks", bad, 100), std::invalid_argument) << bad;
  }
  try {
    ParsePositive("--tasks", "0", 100);
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "--tasks: expected an integer in [1, 100], got \"0\"");
  }
  EXPECT_NO_THROW(CheckSlurmWord("--partition", "gpu-long"));
  EXPECT_THROW(CheckSlurmWord("--partition", "a b"), std::invalid_argument);
  EXPECT_THROW(CheckSlurmWord("--partition", ""), std::invalid_argument);
}

TEST(SlurmIds, SbatchParsableOutput) {
  EXPECT_EQ(ParseSbatchJobId("123\n"), "123");
  EXPECT_EQ(ParseSbatchJobId("456;cluster\n"), "456");
  EXPECT_EQ(ParseSbatchJobId("sbatch: warning: something\n789\n"), "789");
  EXPECT_THROW(ParseSbatchJobId("sbatch: error: Batch job submission failed\n"), std::runtime_error);
  EXPECT_THROW(ParseSbatchJobId(""), std::runtime_error);
}

TEST(SlurmIds, ArrayIndexListIsSlurmSyntax) {
  EXPECT_EQ(ArrayIndexList({1, 2, 3}), "1-3");
  EXPECT_EQ(ArrayIndexList({2, 3}), "2-3");
  EXPECT_EQ(ArrayIndexList({1, 3}), "1,3");
  EXPECT_EQ(ArrayIndexList({2, 4, 5, 7}), "2,4-5,7");
  EXPECT_EQ(ArrayIndexList({}), "");
}

void Write(const fs::path& path, const std::string& text) {
  fs::create_directories(path.parent_path());
  std::ofstream(path) << text;
}

TEST(SlurmStatus, ShardFolderStateFromFilesAlone) {
  const fs::path dir = fs::path(testing::TempDir()) / ("asaa_slurm_state_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  std::vector<PlannedRun> runs(5);
  for (std::size_t i = 0; i < runs.size(); ++i) {
    runs[i].id = "street__asaa__base__s" + std::to_string(i);
    runs[i].config_hash = "h" + std::to_string(i);
  }
  // s0 done; s1 failed by itself (kept); s2 killed from outside (redone);
  // s3 of another configuration (redone); s4 only in progress (no result)
  Write(dir / "runs" / runs[0].id / "metrics.json", "{\"config_hash\": \"h0\", \"status\": \"ok\"}");
  Write(dir / "runs" / runs[1].id / "metrics.json", "{\"config_hash\": \"h1\", \"status\": \"failed\"}");
  Write(dir / "runs" / runs[1].id / "process.json", "{\"exit\": \"exit status 2\"}");
  Write(dir / "runs" / runs[2].id / "metrics.json", "{\"config_hash\": \"h2\", \"status\": \"failed\"}");
  Write(dir / "runs" / runs[2].id / "process.json", "{\"exit\": \"killed by signal SIGTERM\"}");
  Write(dir / "runs" / runs[3].id / "metrics.json", "{\"config_hash\": \"other\", \"status\": \"ok\"}");
  Write(dir / "runs" / (runs[4].id + ".tmp.99") / "metrics.json", "{\"config_hash\": \"h4\", \"status\": \"ok\"}");
  const FolderState st = InspectSweepFolder(dir.string(), runs);
  EXPECT_EQ(st.runs, 5);
  EXPECT_EQ(st.done, 1);
  EXPECT_EQ(st.failed, 1);
  EXPECT_EQ(st.missing, 3);
  EXPECT_EQ(st.missing_ids, (std::vector<std::string>{runs[2].id, runs[3].id, runs[4].id}));
  // a folder that does not exist: everything missing
  EXPECT_EQ(InspectSweepFolder((dir / "nothing").string(), runs).missing, 5);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace asaa::tools
