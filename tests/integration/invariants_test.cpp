// Run-time invariants (sim/meters/invariant_meter.hpp): each warning fires on
// a configuration that switches its module off, and a normal run gets none.
// Real engines: ODE, Bullet, OSMesa depth, the full robot stack.

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "scenarios/episode.hpp"

namespace asaa {
namespace {

using ::testing::HasSubstr;

// the warnings of a short run
std::vector<std::string> Warnings(const std::string& file, const std::vector<std::string>& sets, double seconds) {
  const auto sc = scenarios::LoadScenario(file, sets);
  scenarios::EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = 1;
  o.duration_s = seconds;
  const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
  EXPECT_EQ(m.status, "ok") << m.failure_reason;
  EXPECT_EQ(m.warnings, static_cast<int>(m.warning_messages.size()));
  return m.warning_messages;
}

std::string Joined(const std::vector<std::string>& w) {
  std::string s;
  for (const std::string& x : w) s += x + "\n";
  return s;
}

TEST(Invariants, NormalRunsGetNoWarning) {
  for (const char* file : {"scenarios/street.yaml", "scenarios/arena.yaml"}) {
    const std::vector<std::string> w = Warnings(file, {}, 8.0);
    EXPECT_TRUE(w.empty()) << file << ":\n" << Joined(w);
  }
}

TEST(Invariants, NoTrackWhileAPersonIsInView) {
  const std::vector<std::string> w = Warnings("scenarios/street.yaml", {"detector.min_visible_px=70000"}, 6.0);
  ASSERT_EQ(w.size(), 1u) << Joined(w);
  EXPECT_THAT(w[0], HasSubstr("tracker: no track was ever confirmed, though a pedestrian had been in view for 1.00 s"));
  EXPECT_THAT(w[0], HasSubstr("keys: tracker.confirm_hits"));
}

TEST(Invariants, DepthThatInsertsNothing) {
  // the arena holds nothing beyond 9.5 m: every depth pixel is invalid
  const std::vector<std::string> w = Warnings("scenarios/arena.yaml", {"stereo.min_depth_m=9.5"}, 4.0);
  EXPECT_THAT(Joined(w), HasSubstr("inserted nothing into the map (keys: map.max_range_m"));
}

TEST(Invariants, StoppedStreamsAndAPlannerWithoutPose) {
  std::string w = Joined(Warnings("scenarios/arena.yaml", {"debug.fault=cut_pose", "debug.fault_at_s=0"}, 6.0));
  EXPECT_THAT(w, HasSubstr("sensors: no pose for 10 periods (0.10 s) at t = 0.20 s"));
  EXPECT_THAT(w, HasSubstr("planner: no candidate was checked for 5.00 s from t = 0.10 s"));
  w = Joined(Warnings("scenarios/arena.yaml", {"debug.fault=cut_depth", "debug.fault_at_s=2"}, 3.0));
  EXPECT_THAT(w, HasSubstr("sensors: no depth image for 10 periods (0.33 s) at t = 2.40 s"));
  w = Joined(Warnings("scenarios/arena.yaml", {"debug.fault=cut_encoder", "debug.fault_at_s=1"}, 2.0));
  EXPECT_THAT(w, HasSubstr("sensors: no head encoder angle for 10 periods (0.20 s) at t = 1.30 s"));
}

// a pose stream delayed beyond the image delay: the images wait for their
// pose (before, every one was dropped and no track or map came of the run)
TEST(Invariants, ADelayedPoseStreamStillMapsAndTracks) {
  const auto sc = scenarios::LoadScenario("scenarios/street.yaml", {"pose.delay_s=0.5"});
  scenarios::EpisodeOptions o;
  o.paradigm = "asaa";
  o.seed = 1;
  o.duration_s = 6.0;
  const sim::RunMetrics m = scenarios::RunEpisode(sc, o);
  EXPECT_EQ(m.warnings, 0) << Joined(m.warning_messages);
  EXPECT_GT(m.depth_frames, 150);
  EXPECT_GE(m.tracks_confirmed, 5);
}

}  // namespace
}  // namespace asaa
