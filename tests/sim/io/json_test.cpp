// sim/io/json: the one JSON writer and its reader (the file form, the
// number text, strings escaped and read back).
#include "sim/io/json.hpp"

#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace asaa::sim {
namespace {

TEST(Json, LinesIsOneMemberALine) {
  JsonObject o;
  o.String("name", "ci").Integer("runs", 3).Number("wall_s", 1.5).Raw("list", JsonInlineList({"1", "2"}));
  EXPECT_EQ(o.Lines(), "{\n  \"name\": \"ci\",\n  \"runs\": 3,\n  \"wall_s\": 1.5,\n  \"list\": [1, 2]\n}\n");
  EXPECT_EQ(JsonObject().Lines(), "{\n}\n");
}

TEST(Json, InlineObjectsAndLists) {
  EXPECT_EQ(JsonObject().Integer("a", 1).Number("b", 0.25).Inline(), "{\"a\": 1, \"b\": 0.25}");
  EXPECT_EQ(JsonObject().Inline(), "{}");
  EXPECT_EQ(JsonInlineList({}), "[]");
}

TEST(Json, NumbersAreTheShortestTextThatReadsBack) {
  EXPECT_EQ(FormatDouble(1.0), "1");
  EXPECT_EQ(FormatDouble(0.1), "0.1");
  EXPECT_EQ(FormatDouble(123456789.0), "123456789");
  EXPECT_EQ(FormatDouble(1e-7), "1e-07");
  EXPECT_EQ(JsonNumber(std::numeric_limits<double>::quiet_NaN()), "null");
  EXPECT_EQ(JsonNumber(-std::numeric_limits<double>::infinity()), "null");
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1e6, 1e6);
  for (int i = 0; i < 1000; ++i) {
    const double v = u(rng);
    EXPECT_EQ(std::strtod(FormatDouble(v).c_str(), nullptr), v);
  }
}

TEST(Json, StringsAreEscapedAndReadBack) {
  const std::string s = "a \"quoted\" back\\slash\nnew line\ttab";
  EXPECT_EQ(JsonQuote(s), "\"a \\\"quoted\\\" back\\\\slash\\nnew line\\ttab\"");
  EXPECT_EQ(JsonQuote(std::string(1, '\x01')), "\"\\u0001\"");
  const auto m = ParseFlatJson(JsonObject().String("s", s).Lines());
  EXPECT_EQ(m.at("s"), s);
}

TEST(Json, ReaderKeepsNumberTextAndSkipsNestedValues) {
  const std::string text = JsonObject()
                               .Number("x", 0.30000000000000004)
                               .Raw("nothing", "null")
                               .Raw("nested", JsonObject().Integer("a", 1).Inline())
                               .Raw("list", JsonInlineList({JsonQuote("a,b}")}))
                               .Integer("after", 2)
                               .Lines();
  const auto m = ParseFlatJson(text);
  EXPECT_EQ(m.at("x"), "0.30000000000000004");
  EXPECT_EQ(m.at("nothing"), "null");
  EXPECT_EQ(m.count("nested"), 0u);
  EXPECT_EQ(m.count("list"), 0u);
  EXPECT_EQ(m.at("after"), "2");
  // the nested values' text, when asked for: an inner object reads the same way
  std::map<std::string, std::string> nested;
  EXPECT_EQ(ParseFlatJson(text, &nested), m);
  ASSERT_EQ(nested.size(), 2u);
  EXPECT_EQ(nested.at("nested"), "{\"a\": 1}");
  EXPECT_EQ(nested.at("list"), "[\"a,b}\"]");
  EXPECT_EQ(ParseFlatJson(nested.at("nested")).at("a"), "1");
  EXPECT_THROW((void)ParseFlatJson("[1]"), std::runtime_error);
  EXPECT_THROW((void)ParseFlatJson("{\"a\": 1,"), std::runtime_error);
}

}  // namespace
}  // namespace asaa::sim
