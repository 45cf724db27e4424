// The strict YAML archive: exact error text for every class of bad input,
// --set overrides, sub-tree loading, includes, and dump -> load round trips.

#include "sim/config/yaml_config.hpp"

#include <array>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/testing/scratch_dir.hpp"

#include "core/vehicle.hpp"
#include "sim/config/world_config.hpp"

#include <unistd.h>

namespace asaa::config {
namespace {

using ::testing::HasSubstr;

struct Gaze {
  double lambda1 = 1.0;
  double lambda2 = 2.0;
  double lambda3 = 0.5;
  bool enabled = true;
  template <class A>
  void Serialize(A* a) {
    a->Visit("lambda1", &lambda1);
    a->Visit("lambda2", &lambda2);
    a->Visit("lambda3", &lambda3, Check().NonNegative());
    a->Visit("enabled", &enabled);
  }
};

struct Inner {
  double gain = 1.0;
  int count = 3;
  Eigen::Vector3d v{1.0, 2.0, 3.0};
  template <class A>
  void Serialize(A* a) {
    a->Visit("gain", &gain, Check().Above(0.0).AtMost(5.0));
    a->Visit("count", &count, Check().In(0, 10));
    a->Visit("v", &v, Check().In(-1.0, 4.0));
  }
};

struct Item {
  std::string shape = "box";
  double radius = 0.2;
  Eigen::Vector2d xy{0.0, 0.0};
  template <class A>
  void Serialize(A* a) {
    a->Visit("shape", &shape, Check().OneOf({"box", "cylinder"}).Required());
    a->Visit("radius", &radius, Check().Positive());
    a->Visit("xy", &xy);
  }
};

struct Top {
  std::string name;
  Gaze gaze;
  Inner inner;
  std::vector<Item> items;
  std::vector<double> weights{0.5};
  std::array<double, 3> arr{1.0, 2.0, 3.0};
  std::vector<Eigen::Vector2d> pts;
  std::vector<std::string> tags;
  std::vector<bool> flags;
  template <class A>
  void Serialize(A* a) {
    a->Visit("name", &name, Check().Required());
    a->Visit("gaze", &gaze);
    a->Visit("inner", &inner);
    a->Visit("items", &items);
    a->Visit("weights", &weights, Check().In(0.0, 10.0));
    a->Visit("arr", &arr);
    a->Visit("pts", &pts);
    a->Visit("tags", &tags);
    a->Visit("flags", &flags);
  }
};

/// The message of the ConfigError thrown by f, or "" when nothing is thrown.
template <class F>
std::string ErrorOf(F f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

std::string LoadError(const std::string& text, const std::vector<std::string>& sets = {}) {
  return ErrorOf([&] { (void)LoadYamlString<Top>(text, "t.yaml", sets); });
}


std::string WriteFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(ConfigLoad, ValidFileKeepsDefaultsForAbsentKeys) {
  const Top t = LoadYamlString<Top>(
      "name: demo\n"
      "gaze:\n"
      "  lambda3: 0.25\n"
      "items:\n"
      "  - shape: cylinder\n"
      "    xy: [1.5, -2]\n"
      "pts: [[1, 2], [3, 4]]\n"
      "tags: [a, b]\n",
      "t.yaml");
  EXPECT_EQ(t.name, "demo");
  EXPECT_EQ(t.gaze.lambda3, 0.25);
  EXPECT_EQ(t.gaze.lambda1, 1.0);
  EXPECT_TRUE(t.gaze.enabled);
  EXPECT_EQ(t.inner.count, 3);
  ASSERT_EQ(t.items.size(), 1u);
  EXPECT_EQ(t.items[0].shape, "cylinder");
  EXPECT_EQ(t.items[0].radius, 0.2);
  EXPECT_EQ(t.items[0].xy, Eigen::Vector2d(1.5, -2.0));
  ASSERT_EQ(t.pts.size(), 2u);
  EXPECT_EQ(t.pts[1], Eigen::Vector2d(3.0, 4.0));
  EXPECT_EQ(t.weights, std::vector<double>{0.5});
  EXPECT_EQ(t.tags, (std::vector<std::string>{"a", "b"}));
}

TEST(ConfigLoad, EmptyMapValueMeansDefaults) {
  const Top t = LoadYamlString<Top>("name: x\ngaze:\n", "t.yaml");
  EXPECT_EQ(t.gaze.lambda2, 2.0);
}

TEST(ConfigErrors, MalformedYaml) {
  EXPECT_THAT(LoadError("name: x\ngaze: [1, 2\ninner: {}\n"),
              HasSubstr("t.yaml:3:6: malformed YAML: "));
  EXPECT_THAT(LoadError("name: x\n---\nname: y\n"),
              HasSubstr("t.yaml:3:1: malformed YAML: more than one document"));
}

TEST(ConfigErrors, UnknownKeyWithSuggestion) {
  EXPECT_EQ(LoadError("name: demo\ngaze:\n  lamda3: 0.1\n"),
            "t.yaml:3:3: gaze.lamda3: unknown key (did you mean \"lambda3\"?)");
}

TEST(ConfigErrors, UnknownKeyListsValidKeys) {
  EXPECT_EQ(LoadError("name: demo\ngaze:\n  zzz: 1\n"),
            "t.yaml:3:3: gaze.zzz: unknown key (valid keys: \"lambda1\", \"lambda2\", "
            "\"lambda3\", \"enabled\")");
}

TEST(ConfigErrors, DuplicateKey) {
  EXPECT_EQ(LoadError("name: x\nname: y\n"), "t.yaml:2:1: name: duplicate key (first at line 1)");
}

TEST(ConfigErrors, WrongType) {
  EXPECT_EQ(LoadError("name: x\ninner:\n  gain: fast\n"),
            "t.yaml:3:9: inner.gain: expected a number in (0, 5], got \"fast\"");
  EXPECT_EQ(LoadError("name: x\ninner:\n  gain: {a: 1}\n"),
            "t.yaml:3:9: inner.gain: expected a number in (0, 5], got a map");
  EXPECT_EQ(LoadError("name: x\ngaze:\n  enabled: yes\n"),
            "t.yaml:3:12: gaze.enabled: expected true or false, got \"yes\"");
  EXPECT_EQ(LoadError("name: x\ngaze: 3\n"), "t.yaml:2:7: gaze: expected a map, got \"3\"");
  EXPECT_EQ(LoadError("name: [a]\n"), "t.yaml:1:7: name: expected a string, got a list");
  EXPECT_EQ(LoadError("- 1\n"), "t.yaml:1:1: expected a map, got a list");
  EXPECT_EQ(LoadError("name: x\nitems: {a: 1}\n"),
            "t.yaml:2:8: items: expected a list of maps, got a map");
}

TEST(ConfigErrors, IntegersAreWhole) {
  EXPECT_EQ(LoadError("name: x\ninner:\n  count: 1.5\n"),
            "t.yaml:3:10: inner.count: expected an integer in [0, 10], got \"1.5\"");
  EXPECT_EQ(LoadError("name: x\ninner:\n  count: 11\n"),
            "t.yaml:3:10: inner.count: expected an integer in [0, 10], got \"11\"");
  EXPECT_EQ(LoadYamlString<Top>("name: x\ninner: {count: 10}\n", "t.yaml").inner.count, 10);
}

TEST(ConfigErrors, OutOfRangeOpenAndClosedBounds) {
  // (0, 5]: 0 is out, 5 is in
  EXPECT_EQ(LoadError("name: x\ninner:\n  gain: 0\n"),
            "t.yaml:3:9: inner.gain: expected a number in (0, 5], got \"0\"");
  EXPECT_EQ(LoadYamlString<Top>("name: x\ninner: {gain: 5}\n", "t.yaml").inner.gain, 5.0);
  EXPECT_EQ(LoadError("name: x\ninner:\n  gain: 5.000001\n"),
            "t.yaml:3:9: inner.gain: expected a number in (0, 5], got \"5.000001\"");
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda3: -0.1\n"),
            "t.yaml:3:12: gaze.lambda3: expected a number in [0, 1e6], got \"-0.1\"");
  EXPECT_EQ(LoadError("name: x\nitems:\n  - {shape: box, radius: 0}\n"),
            "t.yaml:3:26: items[0].radius: expected a number in (0, 1e6], got \"0\"");
}

TEST(ConfigErrors, NonFiniteRejected) {
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda1: .nan\n"),
            "t.yaml:3:12: gaze.lambda1: expected a number in [-1e6, 1e6], got \".nan\"");
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda1: inf\n"),
            "t.yaml:3:12: gaze.lambda1: expected a number in [-1e6, 1e6], got \"inf\"");
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda1: -.inf\n"),
            "t.yaml:3:12: gaze.lambda1: expected a number in [-1e6, 1e6], got \"-.inf\"");
}

// a number with only a lower bound still has the magnitude ceiling (Positive()
// took 1e308); world geometry has physical bounds of its own
TEST(ConfigErrors, EveryNumberIsBounded) {
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda3: 1e308\n"),
            "t.yaml:3:12: gaze.lambda3: expected a number in [0, 1e6], got \"1e308\"");
  EXPECT_EQ(LoadError("name: x\ngaze:\n  lambda1: -2e6\n"),
            "t.yaml:3:12: gaze.lambda1: expected a number in [-1e6, 1e6], got \"-2e6\"");
  EXPECT_EQ(LoadYamlString<Top>("name: x\ngaze: {lambda3: 1e6}\n", "t.yaml").gaze.lambda3, 1e6);
  const std::string pole =
      "name: w\nbounds: {min: [0, 0], max: [1, 1]}\n"
      "objects:\n  - {type: cylinder, position: [0, 0, 1], radius: 1e308}\n";
  EXPECT_EQ(ErrorOf([&] { (void)LoadYamlString<sim::WorldConfig>(pole, "w.yaml"); }),
            "w.yaml:4:51: objects[0].radius: expected a number in (0, 1000], got \"1e308\"");
}

// the pedestrians of all groups together, as the simulation rounds them
TEST(ConfigErrors, PedestrianCountIsLimited) {
  std::string w = "name: w\nbounds: {min: [0, 0], max: [10, 10]}\npedestrian_groups:\n";
  for (int i = 0; i < 10; ++i) {
    w += "  - {count: 1000, spawn: {min: [0, 0], max: [1, 1]}, goal: {min: [9, 9], max: [10, 10]}}\n";
  }
  EXPECT_EQ(ErrorOf([&] { (void)LoadYamlString<sim::WorldConfig>(w, "w.yaml"); }),
            "w.yaml:4:3: pedestrian_groups: expected at most 1000 pedestrians in all groups "
            "(each count x density_scale), got 10000");
  const std::string one =
      "name: w\nbounds: {min: [0, 0], max: [10, 10]}\ndensity_scale: 2.0\npedestrian_groups:\n"
      "  - {count: 500, spawn: {min: [0, 0], max: [1, 1]}, goal: {min: [9, 9], max: [10, 10]}}\n";
  EXPECT_EQ(LoadYamlString<sim::WorldConfig>(one, "w.yaml").TotalPedestrians(), 1000.0);
  EXPECT_THAT(ErrorOf([&] { (void)LoadYamlString<sim::WorldConfig>(one, "w.yaml", {"density_scale=2.01"}); }),
              ::testing::HasSubstr("got 1005"));
}

// an oversize file is refused from its size, before it is read
TEST(ConfigErrors, OversizeFileRefusedBeforeReading) {
  const test::ScratchDir scratch("config_test_oversize");
  const std::string path = scratch / "big.yaml";
  std::ofstream(path) << "name: x\n" << std::string(kMaxConfigBytes, '#');
  EXPECT_EQ(ErrorOf([&] { (void)LoadYamlFile<Top>(path); }),
            path + ": too large for a configuration file (" + std::to_string(kMaxConfigBytes + 8) +
                " bytes; the limit is 2097152)");
  EXPECT_EQ(ErrorOf([&] { (void)LoadYamlFile<Top>(path, {"name=" + std::string(kMaxSetBytes, 'a')}); }),
            path + ": too large for a configuration file (" + std::to_string(kMaxConfigBytes + 8) +
                " bytes; the limit is 2097152)");
  EXPECT_THAT(ErrorOf([&] { (void)LoadYamlString<Top>("name: x\n", "t.yaml", {"name=" + std::string(kMaxSetBytes, 'a')}); }),
              ::testing::HasSubstr("too long (65541 bytes; the limit is 65536)"));
}

// found by tools/fuzz: yaml-cpp 0.7 took a stray ',' for an empty document
// (all defaults, silently) and its LoadAll looped until memory ran out
TEST(ConfigErrors, StrayCommaIsMalformedNotAnEmptyDocument) {
  EXPECT_EQ(LoadError(", 1]\n"),
            "t.yaml:1:1: malformed YAML: unexpected character here (a ',' or closing bracket outside a list or map?)");
  EXPECT_EQ(LoadError("# a comment\n, -10.0]\n  max: [10.0, 10.0]\n"),
            "t.yaml:2:1: malformed YAML: unexpected character here (a ',' or closing bracket outside a list or map?)");
  EXPECT_EQ(LoadError("name: x\n", {"inner.gain=,"}),
            "--set inner.gain=,: malformed YAML value: unexpected character here (a ',' or closing bracket "
            "outside a list or map?)");
  EXPECT_EQ(LoadError("name: a\n---\nname: b\n"), "t.yaml:3:1: malformed YAML: more than one document");
  EXPECT_EQ(LoadError(""), "t.yaml:1:1: name: missing required key");  // an empty file is an empty map
}

// yaml-cpp takes a leading NUL for UTF-16/32 and printed garbled text
TEST(ConfigErrors, NulByteIsNotText) {
  EXPECT_EQ(LoadError(std::string("\0name: x\n", 9)),
            "t.yaml:1:1: not a text file (a NUL byte); expected UTF-8 YAML");
  EXPECT_EQ(LoadError(std::string("name: x\ninner:\n  ga\0in: 1\n", 26)),
            "t.yaml:3:5: not a text file (a NUL byte); expected UTF-8 YAML");
}

TEST(ConfigErrors, MissingRequiredKey) {
  EXPECT_EQ(LoadError("gaze: {}\n"), "t.yaml:1:1: name: missing required key");
  EXPECT_EQ(LoadError(""), "t.yaml:1:1: name: missing required key");
  EXPECT_EQ(LoadError("name: x\nitems:\n  - radius: 1\n"),
            "t.yaml:3:5: items[0].shape: missing required key");
}

TEST(ConfigErrors, WrongVectorLength) {
  EXPECT_EQ(LoadError("name: x\ninner:\n  v: [1, 2]\n"),
            "t.yaml:3:6: inner.v: expected a list of 3 numbers, got 2");
  EXPECT_EQ(LoadError("name: x\narr: 7\n"), "t.yaml:2:6: arr: expected a list of 3 numbers, got \"7\"");
  EXPECT_EQ(LoadError("name: x\npts: [[1, 2], [3]]\n"),
            "t.yaml:2:15: pts[1]: expected a list of 2 numbers, got 1");
  // the Check applies to each element
  EXPECT_EQ(LoadError("name: x\ninner:\n  v: [1, 2, 9]\n"),
            "t.yaml:3:13: inner.v[2]: expected a number in [-1, 4], got \"9\"");
}

TEST(ConfigErrors, BadOneOf) {
  EXPECT_EQ(LoadError("name: x\nitems:\n  - shape: sphere\n"),
            "t.yaml:3:12: items[0].shape: expected one of \"box\", \"cylinder\", got \"sphere\"");
}

TEST(ConfigErrors, MissingFile) {
  EXPECT_EQ(ErrorOf([] { (void)LoadYamlFile<Top>("/nonexistent/dir/x.yaml"); }),
            "/nonexistent/dir/x.yaml: cannot open file");
}

TEST(ConfigErrors, FileErrorsNameThePath) {
  const test::ScratchDir scratch("config_test_file_errors");
  const std::string& dir = scratch.path();
  const std::string path = WriteFile(dir, "w.yaml", "name: x\ninner:\n  gain: fast\n");
  EXPECT_EQ(ErrorOf([&] { (void)LoadYamlFile<Top>(path); }),
            path + ":3:9: inner.gain: expected a number in (0, 5], got \"fast\"");
  const std::string ok = WriteFile(dir, "ok.yaml", "name: from_file\n");
  EXPECT_EQ(LoadYamlFile<Top>(ok).name, "from_file");
}

TEST(ConfigSet, ChangesValues) {
  const std::string text =
      "name: x\n"
      "items:\n"
      "  - {shape: box, radius: 0.1}\n"
      "  - {shape: box, radius: 0.2}\n";
  const Top t = LoadYamlString<Top>(
      text, "t.yaml",
      {"inner.gain=2.5", "gaze.lambda3=0", "items[1].radius=0.3", "inner.v=[0, 1, 2]",
       "weights=[1,2,3]", "name=renamed", "items[2].shape=cylinder", "items[0].xy=[4,5]"});
  EXPECT_EQ(t.inner.gain, 2.5);
  EXPECT_EQ(t.gaze.lambda3, 0.0);
  EXPECT_EQ(t.name, "renamed");
  EXPECT_EQ(t.inner.v, Eigen::Vector3d(0.0, 1.0, 2.0));
  EXPECT_EQ(t.weights, (std::vector<double>{1.0, 2.0, 3.0}));
  ASSERT_EQ(t.items.size(), 3u);  // index == size appends
  EXPECT_EQ(t.items[0].radius, 0.1);
  EXPECT_EQ(t.items[0].xy, Eigen::Vector2d(4.0, 5.0));
  EXPECT_EQ(t.items[1].radius, 0.3);
  EXPECT_EQ(t.items[2].shape, "cylinder");
  EXPECT_EQ(t.items[2].radius, 0.2);  // default of the new element
}

TEST(ConfigSet, LaterSetWins) {
  const Top t = LoadYamlString<Top>("name: x\n", "t.yaml", {"inner.count=4", "inner.count=5"});
  EXPECT_EQ(t.inner.count, 5);
}

TEST(ConfigSet, BadPath) {
  // the intermediate key exists in the file, and does not
  EXPECT_EQ(LoadError("name: x\ngaze: {lambda1: 1}\n", {"gaze.lamda3=0"}),
            "--set gaze.lamda3=0: gaze.lamda3: unknown key (did you mean \"lambda3\"?)");
  EXPECT_EQ(LoadError("name: x\n", {"gaze.lamda3=0"}),
            "--set gaze.lamda3=0: gaze.lamda3: unknown key (did you mean \"lambda3\"?)");
  EXPECT_THAT(LoadError("name: x\n", {"x.y=abc"}),
              HasSubstr("--set x.y=abc: x: unknown key (valid keys: \"name\", "));
  EXPECT_EQ(LoadError("name: x\n", {"inner..gain=1"}),
            "--set inner..gain=1: bad key path \"inner..gain\" (expected names and [index] "
            "joined by '.')");
  EXPECT_EQ(LoadError("name: x\nitems: [{shape: box}]\n", {"items[3].radius=1"}),
            "--set items[3].radius=1: items[3]: index out of range (the list has 1 elements)");
  EXPECT_EQ(LoadError("name: x\n", {"name.first=1"}),
            "--set name.first=1: name: is a scalar, not a map, so it has no key \"first\"");
}

TEST(ConfigSet, BadValue) {
  EXPECT_EQ(LoadError("name: x\n", {"inner.gain=abc"}),
            "--set inner.gain=abc: inner.gain: expected a number in (0, 5], got \"abc\"");
  EXPECT_EQ(LoadError("name: x\n", {"inner.v=[1,2]"}),
            "--set inner.v=[1,2]: inner.v: expected a list of 3 numbers, got 2");
  EXPECT_EQ(LoadError("name: x\n", {"items[0].shape=sphere"}),
            "--set items[0].shape=sphere: items[0].shape: expected one of \"box\", "
            "\"cylinder\", got \"sphere\"");
  EXPECT_EQ(LoadError("name: x\n", {"items[0].radius=1"}),
            "--set items[0].radius=1: items[0].shape: missing required key");
  EXPECT_THAT(LoadError("name: x\n", {"inner.v=[1,2"}),
              HasSubstr("--set inner.v=[1,2: malformed YAML value: "));
}

TEST(ConfigSet, WithoutEquals) {
  EXPECT_EQ(LoadError("name: x\n", {"inner.gain"}), "--set inner.gain: expected key.path=value");
}

// sets for a sub-tree (the world of a scenario) keep their full text in messages
TEST(ConfigSet, KeyPrefixIsKeptInMessages) {
  EXPECT_EQ(ErrorOf([] { (void)LoadYamlString<Top>("name: x\n", "t.yaml", {"world.inner.gain=9"}, "world."); }),
            "--set world.inner.gain=9: inner.gain: expected a number in (0, 5], got \"9\"");
  EXPECT_EQ(LoadYamlString<Top>("name: x\n", "t.yaml", {"world.inner.gain=2"}, "world.").inner.gain, 2.0);
}

TEST(ConfigSet, FileErrorsStillNameTheFile) {
  // an override elsewhere does not change the origin of the file's own values
  EXPECT_EQ(LoadError("name: x\ninner:\n  gain: fast\n", {"inner.count=2"}),
            "t.yaml:3:9: inner.gain: expected a number in (0, 5], got \"fast\"");
}

TEST(ConfigNode, LoadsSubTree) {
  YamlTree tree = YamlTree::FromString("outer: 1\ninner:\n  gain: 4\n  count: 12\n", "t.yaml");
  Inner in;
  EXPECT_EQ(ErrorOf([&] { LoadYamlNode(tree, "inner", &in); }),
            "t.yaml:4:10: inner.count: expected an integer in [0, 10], got \"12\"");
  tree.ApplySets({"inner.count=7"});
  LoadYamlNode(tree, "inner", &in);
  EXPECT_EQ(in.gain, 4.0);
  EXPECT_EQ(in.count, 7);
}

struct WithWorld {
  std::string title;
  sim::WorldConfig world;
  template <class A>
  void Serialize(A* a) {
    a->Visit("title", &title);
    a->Visit("world", &world, Check().Required());
  }
};

TEST(ConfigNode, IncludeFileNamesTheIncludedFile) {
  const test::ScratchDir scratch("config_test_include");
  const std::string& dir = scratch.path();
  const std::string world = WriteFile(dir, "w.yaml",
                                      "name: w\n"
                                      "bounds: {min: [0, 0], max: [5, 5]}\n"
                                      "density_scale: 20\n");
  const std::string scen = WriteFile(dir, "s.yaml", "title: t\nworld: w.yaml\n");
  YamlTree tree = YamlTree::FromFile(scen);
  EXPECT_EQ(tree.IncludeFile("world", dir), world);
  WithWorld out;
  EXPECT_EQ(ErrorOf([&] { LoadYamlNode(tree, "", &out); }),
            world + ":3:16: world.density_scale: expected a number in [0, 10], got \"20\"");
  tree.ApplySets({"world.density_scale=2"});
  LoadYamlNode(tree, "", &out);
  EXPECT_EQ(out.world.density_scale, 2.0);
  EXPECT_EQ(out.world.bounds.max, Eigen::Vector2d(5.0, 5.0));

  YamlTree missing = YamlTree::FromString("world: nowhere.yaml\n", "s.yaml");
  EXPECT_EQ(ErrorOf([&] { (void)missing.IncludeFile("world", dir); }),
            "s.yaml:1:8: world: cannot open file \"" + dir + "/nowhere.yaml\"");
}

template <class T>
void ExpectRoundTrip(const T& value) {
  const std::string once = DumpYaml(value);
  const T back = LoadYamlString<T>(once, "dump.yaml");
  EXPECT_EQ(DumpYaml(back), once);
}

// a byte-order mark: UTF-8's is skipped, UTF-16's and UTF-32's are refused by name
TEST(ConfigFile, ByteOrderMarks) {
  const test::ScratchDir dir("config_bom");
  const std::string body = "name: demo\n";
  const std::string utf8 = WriteFile(dir.path(), "utf8.yaml", "\xEF\xBB\xBF" + body);
  EXPECT_EQ(LoadYamlFile<Top>(utf8).name, "demo");
  const struct {
    std::string bom, name;
  } refused[] = {{std::string("\xFF\xFE", 2), "UTF-16 LE"},
                 {std::string("\xFE\xFF", 2), "UTF-16 BE"},
                 {std::string("\xFF\xFE\x00\x00", 4), "UTF-32 LE"},
                 {std::string("\x00\x00\xFE\xFF", 4), "UTF-32 BE"}};
  for (const auto& r : refused) {
    const std::string path = WriteFile(dir.path(), "bom.yaml", r.bom + body);
    EXPECT_EQ(ErrorOf([&] { (void)LoadYamlFile<Top>(path); }),
              path + ": starts with a " + r.name + " byte-order mark; expected UTF-8 text (save it as UTF-8)");
  }
}

TEST(ConfigDump, RoundTripTestStruct) {
  Top t;
  t.name = "with \"quotes\" and: colon";
  t.gaze.lambda1 = 0.1;
  t.gaze.lambda2 = 1.0 / 3.0;
  t.gaze.lambda3 = 1e-300;
  t.gaze.enabled = false;
  t.inner.gain = 5.0;
  t.inner.v = Eigen::Vector3d(-0.0, 3.141592653589793, -1.0);
  t.items = {Item{"cylinder", 0.7, {1.25, -2.5}}, Item{}};
  t.weights = {};
  t.pts = {Eigen::Vector2d(1e-7, 2.0)};
  t.tags = {"", "null", "true", "1.5"};
  t.flags = {true, false, true};
  const std::string once = DumpYaml(t);
  const Top back = LoadYamlString<Top>(once, "dump.yaml");
  EXPECT_EQ(DumpYaml(back), once);
  EXPECT_EQ(back.name, t.name);
  EXPECT_EQ(back.gaze.lambda2, t.gaze.lambda2);
  EXPECT_EQ(back.gaze.lambda3, t.gaze.lambda3);
  EXPECT_FALSE(back.gaze.enabled);
  EXPECT_TRUE(std::signbit(back.inner.v.x()));
  EXPECT_EQ(back.inner.v, t.inner.v);
  ASSERT_EQ(back.items.size(), 2u);
  EXPECT_EQ(back.items[0].xy, t.items[0].xy);
  EXPECT_EQ(back.items[0].radius, 0.7);
  EXPECT_TRUE(back.weights.empty());
  EXPECT_EQ(back.pts, t.pts);
  EXPECT_EQ(back.tags, t.tags);
  EXPECT_EQ(back.flags, t.flags);
  EXPECT_THAT(once, HasSubstr("lambda1: 0.1\n"));
  EXPECT_THAT(once, HasSubstr("gain: 5.0\n"));
}

TEST(ConfigDump, RoundTripWorldConfig) {
  sim::WorldConfig w;
  w.name = "street";
  w.bounds.min = Eigen::Vector2d(-20.0, -5.5);
  w.bounds.max = Eigen::Vector2d(20.0, 5.5);
  sim::ObjectConfig box;
  box.position = Eigen::Vector3d(1.0, 2.0, 0.75);
  box.yaw_deg = 33.3;
  sim::ObjectConfig cyl;
  cyl.type = sim::ObjectType::kCylinder;
  cyl.name = "pole";
  cyl.radius = 0.15;
  cyl.texture = 3;
  w.objects = {box, cyl};
  sim::PedestrianGroupConfig g;
  g.name = "crossing";
  g.count = 12;
  g.waypoints = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(1.0, -1.0)};
  w.pedestrian_groups = {g};
  w.density_scale = 0.7;
  ExpectRoundTrip(w);
  const sim::WorldConfig back = LoadYamlString<sim::WorldConfig>(DumpYaml(w), "dump.yaml");
  ASSERT_EQ(back.objects.size(), 2u);
  EXPECT_EQ(back.objects[0].yaw_deg, 33.3);
  EXPECT_EQ(back.objects[1].type, sim::ObjectType::kCylinder);
  EXPECT_EQ(back.objects[1].texture, 3);
  ASSERT_EQ(back.pedestrian_groups.size(), 1u);
  EXPECT_EQ(back.pedestrian_groups[0].waypoints[1], Eigen::Vector2d(1.0, -1.0));
  EXPECT_EQ(back.density_scale, 0.7);
  EXPECT_EQ(back.light_direction, w.light_direction);
}

TEST(ConfigDump, RoundTripVehicleParams) {
  core::VehicleParams v;
  ExpectRoundTrip(v);
  const auto back = LoadYamlString<core::VehicleParams>(DumpYaml(v), "dump.yaml");
  EXPECT_EQ(back.k_thrust, v.k_thrust);
  EXPECT_EQ(back.inertia_kgm2, v.inertia_kgm2);
  EXPECT_EQ(back.rotor_y_m, v.rotor_y_m);
  EXPECT_EQ(back.p_HC, v.p_HC);
  EXPECT_EQ(ErrorOf([] { (void)LoadYamlString<core::VehicleParams>("rotor_dir: [1, 1, -1]\n", "v.yaml"); }),
            "v.yaml:1:12: rotor_dir: expected a list of 4 numbers, got 3");
}

TEST(ConfigDump, FormatDoubleIsShortestExact) {
  EXPECT_EQ(detail::FormatDouble(0.1), "0.1");
  EXPECT_EQ(detail::FormatDouble(1.0), "1.0");
  EXPECT_EQ(detail::FormatDouble(-0.0), "-0.0");
  EXPECT_EQ(detail::FormatDouble(8.54858e-06), "8.54858e-06");
  EXPECT_EQ(detail::FormatDouble(1e21), "1e+21");
  EXPECT_EQ(detail::FormatDouble(10.0), "10.0");
  EXPECT_EQ(detail::FormatDouble(-1234.5), "-1234.5");
  EXPECT_EQ(detail::FormatDouble(0.00025), "0.00025");
  EXPECT_EQ(detail::FormatDouble(0.0), "0.0");
  EXPECT_EQ(detail::FormatDouble(123456789012345.6), "123456789012345.6");
  for (double x : {0.1 + 0.2, 1e-300, 5e-324, 1.7976931348623157e308, 2.0 / 3.0, -7.0e15, 0.0977}) {
    EXPECT_EQ(std::strtod(detail::FormatDouble(x).c_str(), nullptr), x) << detail::FormatDouble(x);
  }
  const double third = 1.0 / 3.0;
  EXPECT_EQ(std::strtod(detail::FormatDouble(third).c_str(), nullptr), third);
}

}  // namespace
}  // namespace asaa::config
