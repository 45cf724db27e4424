// The stack flies on what it perceives, never on truth: switch a sensor off
// by --set and what the robot knows, and does, changes accordingly.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "scenarios/episode.hpp"

namespace asaa {
namespace {

struct Outcome {
  sim::RunMetrics m;
  std::vector<double> x;  // robot x every 0.5 s
};

// the street to x = 20 m in a 1.5x crowd; the map is blind beyond 0.3 m, so
// pedestrians are avoided through the detector and the tracker alone (with
// the full map the robot also keeps D_min from walkers seen as voxels, and
// the detector makes little difference: see the closed-loop issue's note)
Outcome Street(bool detector, std::uint64_t seed) {
  const auto sc = scenarios::LoadScenario(
      "scenarios/street.yaml",
      {std::string("detector.enabled=") + (detector ? "true" : "false"), "task.goal_W=[20, 0, 1.5]",
       "task.timeout_s=30", "world.density_scale=1.5", "map.max_range_m=0.3"});
  Outcome out;
  scenarios::EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = seed;
  o.observer = [&out](const sim::ClosedLoop& loop, const scenarios::TaskState&) {
    if (loop.StepIndex() % 500 == 0) out.x.push_back(loop.world().Quad().p_WB.x());
  };
  out.m = scenarios::RunEpisode(sc, o);
  return out;
}

TEST(Honesty, WithoutTheDetectorNothingIsTrackedAndTheRobotFliesIntoPeople) {
  int with = 0, without = 0;
  for (std::uint64_t seed = 1; seed <= 4; ++seed) {
    const Outcome on = Street(true, seed);
    const Outcome off = Street(false, seed);
    EXPECT_GT(on.m.tracks_confirmed, 5) << "seed " << seed;
    EXPECT_EQ(off.m.tracks_confirmed, 0) << "seed " << seed;  // no truth leaks into the tracker
    EXPECT_EQ(off.m.detection_frames, 0) << "seed " << seed;
    EXPECT_NE(on.x, off.x) << "seed " << seed;
    // the robot's own failures: collisions while it was flying a path, and crashes
    // (pedestrians do not see the robot and walk into it while it hovers)
    with += on.m.collisions_moving + on.m.crashes;
    without += off.m.collisions_moving + off.m.crashes;
  }
  RecordProperty("collisions_moving_and_crashes_with_detector", with);
  RecordProperty("collisions_moving_and_crashes_without_detector", without);
  EXPECT_LT(with, without);
}

TEST(Honesty, WithoutDepthTheRobotHitsStaticObstacles) {
  // the map is built only from the depth images: cut their range to 0.4 m and,
  // with unseen space planned as free, the same arena that every paradigm
  // flies without a collision is not safe
  const auto sc = scenarios::LoadScenario(
      "scenarios/arena.yaml", {"world.pedestrian_groups=[]", "stereo.max_depth_m=0.4",
                               "planner.unknown_space=free",  // else a blind robot never moves
                               "task.goal_changes=8", "task.timeout_s=40"});
  int contacts = 0;
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    scenarios::EpisodeOptions o;
    o.paradigm = "asaa";
    o.seed = seed;
    const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
    contacts += m.collisions + m.crashes;
  }
  EXPECT_GT(contacts, 0);
}

}  // namespace
}  // namespace asaa
