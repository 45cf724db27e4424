// tools/csv: fields quoted and parsed back.

#include <map>
#include <string>
#include <vector>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tools/experiment/csv.hpp"

namespace asaa::tools {
namespace {

using ::testing::HasSubstr;

TEST(Csv, QuotesAndParsesBack) {
  const std::string text = "a," + CsvField("x,y") + "," + CsvField("say \"hi\"\nbye") + "\n1,2,3\n";
  const auto rows = ParseCsv(text);
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0], (std::vector<std::string>{"a", "x,y", "say \"hi\"\nbye"}));
  EXPECT_EQ(rows[1], (std::vector<std::string>{"1", "2", "3"}));
}

}  // namespace
}  // namespace asaa::tools
