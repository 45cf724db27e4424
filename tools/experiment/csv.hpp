#pragma once
// CSV as our files use it (plan.csv, summary.csv, wall_clock.csv, the
// report's tables): RFC 4180 quoting, and parsing where quoted fields may
// hold commas, quotes and newlines.

#include <string>
#include <vector>

namespace asaa::tools {

/// A field as CSV text: quoted (inner quotes doubled) when it holds a comma,
/// a quote or a line break.
std::string CsvField(const std::string& s);
/// The rows of a CSV text, each a list of fields.
std::vector<std::vector<std::string>> ParseCsv(const std::string& text);

}  // namespace asaa::tools
