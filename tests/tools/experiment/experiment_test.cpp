// tools/experiment: strict loading of experiment files with file:line:col
// errors, seeds, grid and variants, run ids, run order and shards.

#include <filesystem>
#include <fstream>
#include <set>
#include <string>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/schema_layout.hpp"
#include "tests/testing/scratch_dir.hpp"

#include "sim/config/yaml_config.hpp"
#include "tools/experiment/experiment.hpp"

#include <unistd.h>

namespace asaa::tools {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

std::string TempFile(const std::string& name, const std::string& text) {
  static const test::ScratchDir dir("experiment_test");  // removed at exit
  const std::string path = dir / name;
  std::ofstream(path) << text;
  return path;
}

std::string LoadError(const std::string& name, const std::string& text) {
  const std::string path = TempFile(name, text);
  try {
    const ExperimentConfig e = LoadExperiment(path);
    (void)PlanSweep(e, path);
  } catch (const config::ConfigError& err) {
    return err.what();
  }
  return "";
}

const char* kGood = R"(name: tiny
scenarios:
  - file: scenarios/street.yaml
    seeds: {first: 3, count: 2}
    sets: ["task.timeout_s=1"]
  - file: scenarios/arena.yaml
    seeds: [7]
paradigms: [asaa, yaw_velocity]
grid:
  - key: camera.fov_deg
    values: [60, 80]
)";

// every key has one writer, the loader (tests/testing/schema_layout.hpp)
TEST(Experiment, NoStructOfTheExperimentSchemaHoldsAFieldOutsideIt) {
  ExperimentConfig e;
  EXPECT_THAT(asaa::testing::SchemaHoles(&e), ::testing::IsEmpty());
}

TEST(Experiment, LoadsAndPlansInOrder) {
  const std::string path = TempFile("good.yaml", kGood);
  const ExperimentConfig e = LoadExperiment(path);
  EXPECT_EQ(e.name, "tiny");
  EXPECT_EQ(e.scenarios[0].seeds.values, (std::vector<int>{3, 4}));
  const SweepPlan plan = PlanSweep(e, path);
  // 2 street seeds + 1 arena seed, x 2 paradigms x 2 variants
  ASSERT_EQ(plan.runs.size(), 12u);
  EXPECT_EQ(plan.runs[0].id, "street__asaa__camera.fov_deg=60__s3");
  EXPECT_EQ(plan.runs[1].id, "street__asaa__camera.fov_deg=60__s4");
  EXPECT_EQ(plan.runs[2].id, "street__yaw_velocity__camera.fov_deg=60__s3");
  EXPECT_EQ(plan.runs[4].id, "street__asaa__camera.fov_deg=80__s3");
  EXPECT_EQ(plan.runs[8].id, "arena__asaa__camera.fov_deg=60__s7");
  EXPECT_EQ(plan.runs[0].scenario_type, "street");
  EXPECT_EQ(plan.runs[0].sets, (std::vector<std::string>{"task.timeout_s=1", "camera.fov_deg=60"}));
  // the hash is of what flies: the same for two seeds, another for another
  // paradigm (its config.yaml says which) or another variant
  EXPECT_EQ(plan.runs[0].config_hash, plan.runs[1].config_hash);
  EXPECT_NE(plan.runs[0].config_hash, plan.runs[2].config_hash);
  EXPECT_NE(plan.runs[0].config_hash, plan.runs[4].config_hash);
  std::set<std::string> ids;
  for (const PlannedRun& r : plan.runs) ids.insert(r.id);
  EXPECT_EQ(ids.size(), plan.runs.size());
}

TEST(Experiment, ShardsPartitionTheRuns) {
  const std::string path = TempFile("good.yaml", kGood);
  const SweepPlan plan = PlanSweep(LoadExperiment(path), path);
  std::multiset<std::string> all;
  for (int k = 1; k <= 5; ++k) {
    for (const PlannedRun& r : ShardRuns(plan.runs, k, 5)) all.insert(r.id);
  }
  EXPECT_EQ(all.size(), plan.runs.size());
  EXPECT_EQ(std::set<std::string>(all.begin(), all.end()).size(), plan.runs.size());
  int k = 0, n = 0;
  ParseShard("2/4", &k, &n);
  EXPECT_EQ(k, 2);
  EXPECT_EQ(n, 4);
  EXPECT_THROW(ParseShard("5/4", &k, &n), std::invalid_argument);
  EXPECT_THROW(ParseShard("0/4", &k, &n), std::invalid_argument);
  EXPECT_THROW(ParseShard("x", &k, &n), std::invalid_argument);
}

TEST(Experiment, VariantsTimesGrid) {
  const std::string path = TempFile("v.yaml", R"(name: v
scenarios: [{file: scenarios/street.yaml, seeds: [1]}]
variants:
  - {name: no_sync, sets: ["use_time_sync=false"]}
  - {name: plain}
grid: [{key: world.density_scale, values: [0.5, 2]}]
)");
  const std::vector<ExperimentVariant> v = ExpandVariants(LoadExperiment(path));
  ASSERT_EQ(v.size(), 4u);
  EXPECT_EQ(v[0].name, "no_sync,world.density_scale=0.5");
  EXPECT_EQ(v[1].name, "no_sync,world.density_scale=2");
  EXPECT_EQ(v[2].name, "plain,world.density_scale=0.5");
  EXPECT_EQ(v[0].sets, (std::vector<std::string>{"use_time_sync=false", "world.density_scale=0.5"}));
}

TEST(Experiment, ErrorsNameFileLineAndColumn) {
  std::string e = LoadError("unknown.yaml", "name: x\nscenarios: []\nseedz: 3\n");
  EXPECT_THAT(e, MatchesRegex(".*unknown\\.yaml:3:1: seedz: .*"));
  e = LoadError("type.yaml", "name: x\njobs: many\nscenarios: [{file: scenarios/street.yaml, seeds: [1]}]\n");
  EXPECT_THAT(e, MatchesRegex(".*type\\.yaml:2:7: jobs: expected an integer.*"));
  e = LoadError("seeds.yaml", "name: x\nscenarios:\n  - file: scenarios/street.yaml\n    seeds: lots\n");
  EXPECT_THAT(e, MatchesRegex(".*seeds\\.yaml:4:12: scenarios\\[0\\]\\.seeds: expected a list of integers or a map "
                              "\\{first, count\\}.*"));
  e = LoadError("range.yaml", "name: x\nscenarios:\n  - file: scenarios/street.yaml\n    seeds: {first: 1}\n");
  EXPECT_THAT(e, HasSubstr("range.yaml:4:12: scenarios[0].seeds.count: missing required key"));
  e = LoadError("wrap.yaml",
                "name: x\nscenarios:\n  - file: scenarios/street.yaml\n    seeds: {first: 2147483647, count: 5}\n");
  EXPECT_THAT(e, HasSubstr("wrap.yaml:4:12: scenarios[0].seeds: expected seeds in [0, 2147483647], got "
                           "{first: 2147483647, count: 5} (last seed 2147483651)"));
  e = LoadError("neg.yaml", "name: x\nscenarios:\n  - file: scenarios/street.yaml\n    seeds: [-1]\n");
  EXPECT_THAT(e, HasSubstr("neg.yaml:4:13: scenarios[0].seeds[0]: expected an integer in [0, 2147483647]"));
  e = LoadError("dup.yaml", "name: x\nscenarios:\n  - file: scenarios/street.yaml\n    seeds: [1, 2, 1]\n");
  EXPECT_THAT(e, HasSubstr("dup.yaml:4:12: scenarios[0].seeds: seed 1 listed twice"));
  e = LoadError("empty.yaml", "name: x\nscenarios: []\n");
  EXPECT_THAT(e, HasSubstr("empty.yaml:2:12: scenarios: expected at least one scenario"));
  e = LoadError("paradigm.yaml",
                "name: x\nscenarios: [{file: scenarios/street.yaml, seeds: [1]}]\nparadigms: [asaa, owl]\n");
  EXPECT_THAT(e, HasSubstr("paradigm.yaml:3:19: paradigms[1]: expected one of"));
  e = LoadError("vname.yaml",
                "name: x\nscenarios: [{file: scenarios/street.yaml, seeds: [1]}]\nvariants:\n  - name: a/b\n");
  EXPECT_THAT(e, HasSubstr("vname.yaml:4:11: variants[0].name: may hold only"));
  e = LoadError("noname.yaml", "scenarios: [{file: scenarios/street.yaml, seeds: [1]}]\n");
  EXPECT_THAT(e, HasSubstr("name: missing required key"));
  e = LoadError("malformed.yaml", "name: x\nscenarios: [\n");
  EXPECT_THAT(e, MatchesRegex(".*malformed\\.yaml:[0-9]+:[0-9]+: malformed YAML.*"));
}

TEST(Experiment, BadOverridePointsAtItsLine) {
  std::string e = LoadError("set.yaml", R"(name: x
scenarios: [{file: scenarios/street.yaml, seeds: [1]}]
variants:
  - name: bad
    sets: ["gaze.lambda1=0", "gaze.lambda9=0"]
)");
  EXPECT_THAT(e, HasSubstr("set.yaml:5:30: "));
  EXPECT_THAT(e, HasSubstr("--set gaze.lambda9=0: "));
  EXPECT_THAT(e, HasSubstr("lambda9"));
  e = LoadError("range_set.yaml", R"(name: x
scenarios: [{file: scenarios/street.yaml, seeds: [1]}]
grid: [{key: camera.fov_deg, values: [60, 500]}]
)");
  EXPECT_THAT(e, HasSubstr("range_set.yaml:3:43: grid[0].values[1]: "));
  EXPECT_THAT(e, HasSubstr("camera.fov_deg"));
  e = LoadError("file.yaml", "name: x\nscenarios: [{file: scenarios/nope.yaml, seeds: [1]}]\n");
  EXPECT_THAT(e, HasSubstr("file.yaml:2:20: scenarios[0].file: scenarios/nope.yaml: cannot open file"));
  e = LoadError("noeq.yaml", "name: x\nsets: [oops]\nscenarios: [{file: scenarios/street.yaml, seeds: [1]}]\n");
  EXPECT_THAT(e, HasSubstr("noeq.yaml:2:8: sets[0]: expected key.path=value"));
}

TEST(Experiment, CommittedFilesLoad) {
  for (const char* f : {"experiments/paper.yaml", "experiments/quick.yaml", "experiments/ci.yaml",
                        "experiments/ablations.yaml", "experiments/paper_large.yaml", "experiments/sensitivity.yaml",
                        "experiments/street36.yaml"}) {
    SCOPED_TRACE(f);
    const std::string path = std::string(ASAA_SOURCE_DIR) + "/" + f;
    const SweepPlan plan = PlanSweep(LoadExperiment(path), path);
    EXPECT_FALSE(plan.runs.empty());
  }
  const std::string paper = std::string(ASAA_SOURCE_DIR) + "/experiments/paper.yaml";
  const SweepPlan plan = PlanSweep(LoadExperiment(paper), paper);
  int street_asaa = 0, arena_asaa = 0, authors_velocity = 0, authors_asaa = 0;
  for (const PlannedRun& r : plan.runs) {
    street_asaa += r.scenario == "street" && r.paradigm == "asaa" && r.variant == "paper";
    arena_asaa += r.scenario == "arena" && r.paradigm == "asaa" && r.variant == "paper";
    authors_velocity += r.variant == "authors" && (r.paradigm == "yaw_velocity" || r.paradigm == "rotating_velocity");
    authors_asaa += r.variant == "authors" && r.paradigm == "asaa";
  }
  EXPECT_GE(street_asaa, 12);  // the paper's 12 runs per paradigm
  EXPECT_EQ(arena_asaa, 10);   // x 10 goal changes (task.goal_changes=10) = 100
  EXPECT_EQ(authors_velocity, 0);  // shared from "paper"
  EXPECT_EQ(authors_asaa, 22);
}

// a variant that runs some paradigms and shares the others' runs
TEST(Experiment, SharedRunsAreCheckedAndPlanned) {
  const std::string head = "name: x\nscenarios: [{file: scenarios/street.yaml, seeds: [1, 2]}]\n"
                           "paradigms: [asaa, yaw_velocity]\n";
  auto load = [&](const std::string& name, const std::string& text) { return TempFile(name, head + text); };
  const std::string ok = load("ok.yaml", "variants:\n  - name: paper\n  - name: authors\n"
                                         "    sets: [\"gaze.cost_form=authors\"]\n    paradigms: [asaa]\n"
                                         "    share_from: paper\n");
  const SweepPlan plan = PlanSweep(LoadExperiment(ok), ok);
  ASSERT_EQ(plan.runs.size(), 6u);  // paper: 2 x 2, authors: asaa x 2
  EXPECT_EQ(plan.runs[4].id, "street__asaa__authors__s1");
  auto error = [&](const std::string& name, const std::string& text) { return LoadError(name, head + text); };
  EXPECT_THAT(error("later.yaml", "variants:\n  - name: a\n    paradigms: [asaa]\n    share_from: b\n  - name: b\n"),
              HasSubstr("later.yaml:7:17: variants[0].share_from: expected the name of an earlier variant, got \"b\""));
  EXPECT_THAT(error("own.yaml", "variants:\n  - name: a\n  - name: b\n    share_from: a\n"),
              HasSubstr("variants[1].share_from: expected the variant's own paradigms"));
  EXPECT_THAT(error("par.yaml", "variants:\n  - name: a\n    paradigms: [yaw_planned]\n"),
              HasSubstr("variants[0].paradigms[0]: \"yaw_planned\" is not among the experiment's paradigms"));
  EXPECT_THAT(error("scn.yaml", "variants:\n  - name: a\n    scenarios: [arena]\n"),
              HasSubstr("variants[0].scenarios[0]: no scenario named \"arena\""));
}

}  // namespace
}  // namespace asaa::tools
