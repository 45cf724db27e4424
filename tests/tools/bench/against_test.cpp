// tools/bench/against: the outcomes two runs' metrics.json differ in (timing
// keys aside), and the paired ratios of pairs, per scenario and pooled.

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/io/json.hpp"
#include "tools/bench/against.hpp"

namespace asaa::tools {
namespace {

using ::testing::ElementsAre;
using ::testing::IsEmpty;

std::string Metrics(double collisions, double wall_s, const std::string& version, double map_us) {
  return sim::JsonObject()
      .String("version", version)
      .Number("sim_time_s", 10.0)
      .Number("wall_time_s", wall_s)
      .Number("real_time_factor", 10.0 / wall_s)
      .Number("collisions", collisions)
      .Raw("timings_us", sim::JsonObject().Number("map", map_us).Inline())
      .Lines();
}

TEST(Against, OutcomesDifferOnlyInWhatIsNotTiming) {
  // another build, another wall time, another map time: the same outcomes
  EXPECT_THAT(DifferingOutcomes(Metrics(3, 1.5, "abc", 2000), Metrics(3, 2.5, "def", 1500)), IsEmpty());
  EXPECT_THAT(DifferingOutcomes(Metrics(3, 1.5, "abc", 2000), Metrics(4, 1.5, "abc", 2000)),
              ElementsAre("collisions"));
  // a key only one build writes is not compared
  const std::string more = sim::JsonObject().Number("collisions", 3).Number("new_meter", 1).Lines();
  const std::string fewer = sim::JsonObject().Number("collisions", 3).Lines();
  EXPECT_THAT(DifferingOutcomes(more, fewer), IsEmpty());
}

BenchPair Pair(const std::string& scenario, double other_cpu, double self_cpu, double sim_s, bool same) {
  BenchPair p;
  p.scenario = scenario;
  p.other = {other_cpu, sim_s, 2000.0};
  p.self = {self_cpu, sim_s, 1000.0};
  if (!same) p.differing = {"collisions"};
  return p;
}

TEST(Against, RatiosArePerScenarioThenPooled) {
  const std::vector<BenchPair> pairs = {Pair("street", 2.0, 1.0, 10.0, true), Pair("arena", 3.0, 3.0, 30.0, true),
                                        Pair("street", 4.0, 3.0, 20.0, false), Pair("arena", 1.0, 1.0, 10.0, true)};
  const std::vector<PairedRatio> s = SummarisePairs(pairs);
  ASSERT_EQ(s.size(), 3u);
  EXPECT_EQ(s[0].scenario, "street");  // in order of first appearance
  EXPECT_EQ(s[1].scenario, "arena");
  EXPECT_EQ(s[2].scenario, "all");
  EXPECT_EQ(s[0].pairs, 2);
  EXPECT_EQ(s[0].same_outcomes, 1);
  EXPECT_EQ(s[2].pairs, 4);
  EXPECT_EQ(s[2].same_outcomes, 3);
  // street: rates 0.2 -> 0.1 and 0.2 -> 0.15: the ratio of their sums, 0.25 / 0.4
  EXPECT_DOUBLE_EQ(s[0].cpu.estimate, 0.25 / 0.4);
  EXPECT_DOUBLE_EQ(s[0].other_cpu_per_sim_s, 6.0 / 30.0);
  EXPECT_DOUBLE_EQ(s[0].self_cpu_per_sim_s, 4.0 / 30.0);
  EXPECT_LE(s[0].cpu.lo, s[0].cpu.estimate);
  EXPECT_GE(s[0].cpu.hi, s[0].cpu.estimate);
  // arena: the same rates in both builds, every resample the same
  EXPECT_DOUBLE_EQ(s[1].cpu.estimate, 1.0);
  EXPECT_DOUBLE_EQ(s[1].cpu.lo, 1.0);
  EXPECT_DOUBLE_EQ(s[1].cpu.hi, 1.0);
  EXPECT_EQ(s[1].cpu_test.p, 1.0);
  // the map: half a frame's time in every pair
  EXPECT_DOUBLE_EQ(s[2].map.estimate, 0.5);
  EXPECT_DOUBLE_EQ(s[2].other_map_us, 2000.0);
  EXPECT_DOUBLE_EQ(s[2].self_map_us, 1000.0);
  EXPECT_TRUE(SummarisePairs({}).empty());
}

}  // namespace
}  // namespace asaa::tools
