#pragma once
// JSON, written one way and read back one way: every JSON file of the
// program (metrics.json, process.json, sweep.json, slurm.json, the regress
// baseline) is an object with one member a line, whose values are scalars
// or short lists and objects on that line. Numbers are the shortest text
// that reads back to the same double, so summary.csv can copy a number's
// text from metrics.json unchanged.
//
// Why not nlohmann::json: its dump() puts every element of a nested list or
// object on a line of its own (or the whole file on one line), writes 1.0
// where we write 1 and reads numbers into doubles (losing the text), so the
// committed file formats would change.

#include <map>
#include <string>
#include <utility>
#include <vector>

namespace asaa::sim {

/// A JSON string literal of s: quote, backslash, newline and tab escaped,
/// other control characters as \u00XX.
[[nodiscard]] std::string JsonQuote(const std::string& s);

/// The shortest %g text (6 to 17 significant digits) that reads back as v;
/// "nan", "inf", "-inf" when not finite.
[[nodiscard]] std::string FormatDouble(double v);

/// A number's JSON text: FormatDouble(v), null when not finite ("no value").
[[nodiscard]] std::string JsonNumber(double v);

/// "[a, b]" of JSON texts.
[[nodiscard]] std::string JsonInlineList(const std::vector<std::string>& values);

/// A JSON object built member by member, in order.
class JsonObject {
 public:
  /// A member whose value is already JSON text.
  JsonObject& Raw(const std::string& key, const std::string& json);
  JsonObject& String(const std::string& key, const std::string& value);
  JsonObject& Number(const std::string& key, double value);
  JsonObject& Integer(const std::string& key, long long value);

  /// The object with one member a line (two spaces in) and a final newline:
  /// the form of our JSON files.
  [[nodiscard]] std::string Lines() const;
  /// The object on one line: {"a": 1, "b": 2}.
  [[nodiscard]] std::string Inline() const;

 private:
  std::vector<std::pair<std::string, std::string>> members_;  // key, JSON text
};

/// Reads an object of ours (as JsonObject::Lines writes it) into key -> the
/// text of its value: strings unescaped, numbers and literals as written,
/// nested lists and objects skipped (their text, as written, into *nested
/// when given: read an inner object with ParseFlatJson again). Throws
/// std::runtime_error.
[[nodiscard]] std::map<std::string, std::string> ParseFlatJson(
    const std::string& text, std::map<std::string, std::string>* nested = nullptr);

}  // namespace asaa::sim
