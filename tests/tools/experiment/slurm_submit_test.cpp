// tools/experiment/slurm_submit: SubmitSlurm checks its options before it
// writes anything, refuses a folder that holds another sweep, writes the
// folder and submits nothing on a dry run, and submits the array and the
// merge job through sbatch (a stand-in on PATH), keeping the shards of the
// first submission when it is called again.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"
#include "sim/io/file.hpp"
#include "tools/experiment/slurm_submit.hpp"

namespace asaa::tools {
namespace {

namespace fs = std::filesystem;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

SlurmRequest Request(const std::string& out) {
  SlurmRequest r;
  r.experiment = "experiments/ci.yaml";
  r.out = out;
  r.tasks = "3";
  r.cpus_per_task = "2";
  return r;
}

// the message of what f throws as E, empty when it throws nothing
template <class E, class F>
std::string Thrown(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  return "";
}

TEST(SlurmSubmit, BadOptionsFailBeforeAnythingIsWritten) {
  const test::ScratchDir dir("slurm_submit_options");
  const std::string out = dir / "sweep";
  std::ostringstream os;
  SlurmRequest r = Request(out);
  r.cpus_per_task = "0";
  EXPECT_THAT(Thrown<std::invalid_argument>([&] { (void)SubmitSlurm(r, os); }), HasSubstr("--cpus-per-task"));
  r = Request(out);
  r.time_limit = "1:99:00";
  EXPECT_THAT(Thrown<std::invalid_argument>([&] { (void)SubmitSlurm(r, os); }), HasSubstr("--time"));
  r = Request(out);
  r.sbatch_args = {"account=lab"};
  EXPECT_THAT(Thrown<std::invalid_argument>([&] { (void)SubmitSlurm(r, os); }), HasSubstr("--sbatch-arg"));
  r = Request(out);
  r.tasks = "100000";
  EXPECT_THAT(Thrown<std::invalid_argument>([&] { (void)SubmitSlurm(r, os); }),
              HasSubstr("--tasks: expected at most"));
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(os.str(), "");
}

TEST(SlurmSubmit, RefusesAFolderWithASweepItDidNotSubmit) {
  const test::ScratchDir dir("slurm_submit_foreign");
  const std::string out = dir / "sweep";
  fs::create_directories(out);
  std::ofstream(out + "/summary.csv") << "run_id\n";
  std::ostringstream os;
  EXPECT_THAT(Thrown<std::runtime_error>([&] { (void)SubmitSlurm(Request(out), os); }),
              HasSubstr("did not submit"));
  EXPECT_FALSE(fs::exists(out + "/slurm"));
}

TEST(SlurmSubmit, DryRunWritesTheFolderAndSubmitsNothing) {
  const test::ScratchDir dir("slurm_submit_dry");
  const std::string out = dir / "sweep";
  SlurmRequest r = Request(out);
  r.dry_run = true;
  std::ostringstream os;
  const SlurmSubmitResult res = SubmitSlurm(r, os);
  EXPECT_FALSE(res.submitted);
  EXPECT_EQ(res.job.tasks, 3);
  EXPECT_EQ(res.job.cpus_per_task, 2);
  EXPECT_EQ(res.job.binary, out + "/slurm/asaa");
  EXPECT_THAT(res.shards, ElementsAre(1, 2, 3));
  for (const char* f : {"plan.csv", "slurm/asaa", "slurm/array.sbatch", "slurm/merge.sbatch", "slurm/slurm.json"}) {
    EXPECT_TRUE(fs::exists(out + "/" + f)) << f;
  }
  EXPECT_FALSE(fs::exists(out + "/slurm/submissions.csv"));
  EXPECT_THAT(os.str(), HasSubstr("runs in 3 shards of 2 CPUs, into " + out + "\n"));
  EXPECT_THAT(os.str(), HasSubstr("==> " + out + "/slurm/array.sbatch <==\n" +
                                  sim::ReadTextFile(out + "/slurm/array.sbatch")));
  EXPECT_THAT(os.str(), HasSubstr("dry run, nothing submitted; to submit by hand:\n  sbatch " + out +
                                  "/slurm/array.sbatch\n  sbatch --dependency=afterany:<array job id> " + out +
                                  "/slurm/merge.sbatch\n"));
}

// sbatch and squeue stand-ins first on PATH for the test's lifetime
class FakeSlurm {
 public:
  explicit FakeSlurm(const std::string& bin) : old_path_(std::getenv("PATH") ? std::getenv("PATH") : "") {
    fs::create_directories(bin);
    std::ofstream(bin + "/sbatch") << "#!/bin/sh\necho \"$*\" >> " << bin << "/calls\necho '77;cluster'\n";
    std::ofstream(bin + "/squeue") << "#!/bin/sh\nexit 0\n";
    for (const char* f : {"/sbatch", "/squeue"}) fs::permissions(bin + f, fs::perms::owner_all);
    setenv("PATH", (bin + ":" + old_path_).c_str(), 1);
  }
  ~FakeSlurm() { setenv("PATH", old_path_.c_str(), 1); }

 private:
  std::string old_path_;
};

TEST(SlurmSubmit, SubmitsTheArrayThenTheMergeJobAndKeepsItsShards) {
  const test::ScratchDir dir("slurm_submit_jobs");
  const std::string out = dir / "sweep";
  const FakeSlurm slurm(dir / "bin");
  std::ostringstream os;
  const SlurmSubmitResult first = SubmitSlurm(Request(out), os);
  EXPECT_TRUE(first.submitted);
  EXPECT_EQ(first.submission.array_job, "77");
  EXPECT_EQ(first.submission.array_tasks, "1-3");
  EXPECT_EQ(first.submission.merge_job, "77");
  EXPECT_EQ(sim::ReadTextFile(dir / "bin/calls"), "--parsable " + out + "/slurm/array.sbatch\n--parsable " +
                                                      "--dependency=afterany:77 " + out + "/slurm/merge.sbatch\n");
  EXPECT_THAT(os.str(), HasSubstr("array job 77 (tasks 1-3)\nmerge job 77 (merge + report, after the array ends)\n"));
  ASSERT_EQ(ReadSubmissions(out).size(), 1u);

  // again: the first submission's shards (no run finished, so all of them); another --tasks is refused
  SlurmRequest again = Request(out);
  again.tasks = "";
  const SlurmSubmitResult second = SubmitSlurm(again, os);
  EXPECT_EQ(second.job.tasks, 3);
  EXPECT_THAT(second.shards, ElementsAre(1, 2, 3));
  EXPECT_EQ(ReadSubmissions(out).size(), 2u);
  again.tasks = "2";
  EXPECT_THAT(Thrown<std::invalid_argument>([&] { (void)SubmitSlurm(again, os); }),
              HasSubstr("was submitted with --tasks 3"));
}

}  // namespace
}  // namespace asaa::tools
