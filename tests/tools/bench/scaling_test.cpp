// tools/bench/scaling: the points of `bench --scaling` are the overrides that
// give each requested value, and a list that cannot be flown is refused with
// the option's name before any episode flies.

#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "sim/io/json.hpp"
#include "tools/bench/scaling.hpp"

namespace asaa::tools {
namespace {

using ::testing::ElementsAre;
using ::testing::HasSubstr;

sim::WorldConfig WorldWith(int pedestrians) {
  sim::WorldConfig w;
  w.pedestrian_groups.clear();
  sim::PedestrianGroupConfig g;
  g.count = pedestrians;
  w.pedestrian_groups.push_back(g);
  return w;
}

TEST(Scaling, PointsAreTheOverridesOfEachValue) {
  ScalingRequest r;
  r.pedestrians = "0,15,30";
  r.images = "320x240";
  r.maps = "64";
  const std::vector<ScalingPoint> p = ScalingPoints(r, WorldWith(30));
  ASSERT_EQ(p.size(), 5u);
  EXPECT_EQ(p[0].axis, "pedestrians");
  EXPECT_THAT(p[0].sets, ElementsAre("world.density_scale=" + sim::FormatDouble(0.0)));
  EXPECT_THAT(p[1].sets, ElementsAre("world.density_scale=" + sim::FormatDouble(0.5)));
  EXPECT_THAT(p[2].sets, ElementsAre("world.density_scale=" + sim::FormatDouble(1.0)));
  EXPECT_EQ(p[3].axis, "image");
  EXPECT_EQ(p[3].value, "320x240");
  EXPECT_THAT(p[3].sets, ElementsAre("camera.width=320", "camera.height=240"));
  EXPECT_EQ(p[4].axis, "map");
  EXPECT_THAT(p[4].sets, ElementsAre("map.size_log2=6"));
}

// the option and message of the OptionError that ScalingPoints throws
std::string Refusal(const ScalingRequest& r, const sim::WorldConfig& w) {
  try {
    (void)ScalingPoints(r, w);
  } catch (const OptionError& e) {
    return e.option() + ": " + e.what();
  }
  return "";
}

TEST(Scaling, ListsThatCannotBeFlownNameTheirOption) {
  ScalingRequest r;
  r.pedestrians = "abc";
  EXPECT_EQ(Refusal(r, WorldWith(30)), "--pedestrians: expected integers >= 0, got \"abc\"");
  r.pedestrians = "301";
  EXPECT_EQ(Refusal(r, WorldWith(30)), "--pedestrians: at most 10x the world's 30, got 301");
  r.pedestrians = "5";
  EXPECT_EQ(Refusal(r, WorldWith(0)), "--pedestrians: the world has no pedestrian groups to scale");
  r = ScalingRequest();
  r.images = "320";
  EXPECT_EQ(Refusal(r, WorldWith(30)), "--images: expected WxH sizes, got \"320\"");
  r = ScalingRequest();
  r.maps = "48";
  EXPECT_THAT(Refusal(r, WorldWith(30)), HasSubstr("--maps: expected powers of two"));
}

}  // namespace
}  // namespace asaa::tools
