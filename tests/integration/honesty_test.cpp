// The stack flies on what it perceives: without detections the tracker is
// blind, and asaa collides with pedestrians more often.

#include <gtest/gtest.h>

#include "scenarios/episode.hpp"

namespace asaa {
namespace {

int PedestrianCollisions(bool detector, std::uint64_t seed) {
  const auto sc = scenarios::LoadScenario(
      "scenarios/street.yaml",
      {std::string("detector.enabled=") + (detector ? "true" : "false"), "task.goal_W=[26, 0, 1.5]",
       "task.timeout_s=45", "world.density_scale=1.5"});
  scenarios::EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = seed;
  const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
  return m.collisions_pedestrian + m.crashes;
}

TEST(Honesty, WithoutTheDetectorPedestrianCollisionsRise) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    with += PedestrianCollisions(true, seed);
    without += PedestrianCollisions(false, seed);
  }
  RecordProperty("with_detector", with);
  RecordProperty("without_detector", without);
  EXPECT_GT(without, with) << "with detector " << with << ", without " << without;
}

}  // namespace
}  // namespace asaa
