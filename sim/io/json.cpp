#include "sim/io/json.hpp"

#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

namespace asaa::sim {

std::string JsonQuote(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      default:
        if (static_cast<unsigned char>(c) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof(buf), "\\u%04x", c);
          out += buf;
        } else {
          out += c;
        }
    }
  }
  return out + "\"";
}

std::string FormatDouble(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  for (int precision = 6; precision <= 17; ++precision) {
    std::snprintf(buf, sizeof(buf), "%.*g", precision, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  return buf;
}

std::string JsonNumber(double v) { return std::isfinite(v) ? FormatDouble(v) : "null"; }

std::string JsonInlineList(const std::vector<std::string>& values) {
  std::string s = "[";
  for (std::size_t i = 0; i < values.size(); ++i) s += (i ? ", " : "") + values[i];
  return s + "]";
}

JsonObject& JsonObject::Raw(const std::string& key, const std::string& json) {
  members_.emplace_back(key, json);
  return *this;
}

JsonObject& JsonObject::String(const std::string& key, const std::string& value) {
  return Raw(key, JsonQuote(value));
}

JsonObject& JsonObject::Number(const std::string& key, double value) { return Raw(key, JsonNumber(value)); }

JsonObject& JsonObject::Integer(const std::string& key, long long value) {
  return Raw(key, std::to_string(value));
}

std::string JsonObject::Lines() const {
  std::string s = "{\n";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    s += "  " + JsonQuote(members_[i].first) + ": " + members_[i].second + (i + 1 < members_.size() ? ",\n" : "\n");
  }
  return s + "}\n";
}

std::string JsonObject::Inline() const {
  std::string s = "{";
  for (std::size_t i = 0; i < members_.size(); ++i) {
    s += (i ? ", " : "") + JsonQuote(members_[i].first) + ": " + members_[i].second;
  }
  return s + "}";
}

std::map<std::string, std::string> ParseFlatJson(const std::string& text, std::map<std::string, std::string>* nested) {
  std::map<std::string, std::string> out;
  std::size_t i = 0;
  auto skip = [&] {
    while (i < text.size() && std::isspace(static_cast<unsigned char>(text[i]))) ++i;
  };
  auto read_string = [&]() {
    std::string s;
    ++i;  // opening quote
    while (i < text.size() && text[i] != '"') {
      if (text[i] == '\\' && i + 1 < text.size()) {
        ++i;
        const char c = text[i];
        s += c == 'n' ? '\n' : c == 't' ? '\t' : c;
      } else {
        s += text[i];
      }
      ++i;
    }
    ++i;  // closing quote
    return s;
  };
  skip();
  if (i >= text.size() || text[i] != '{') throw std::runtime_error("metrics JSON: expected '{'");
  ++i;
  while (true) {
    skip();
    if (i >= text.size()) throw std::runtime_error("metrics JSON: unexpected end");
    if (text[i] == '}') break;
    if (text[i] == ',') { ++i; continue; }
    if (text[i] != '"') throw std::runtime_error("metrics JSON: expected a key");
    const std::string key = read_string();
    skip();
    if (i >= text.size() || text[i] != ':') throw std::runtime_error("metrics JSON: expected ':'");
    ++i;
    skip();
    if (text[i] == '"') {
      out[key] = read_string();
    } else if (text[i] == '[' || text[i] == '{') {
      // nested values are skipped (balanced brackets, strings respected)
      const std::size_t start = i;
      int depth = 0;
      do {
        if (text[i] == '"') { read_string(); continue; }
        if (text[i] == '[' || text[i] == '{') ++depth;
        if (text[i] == ']' || text[i] == '}') --depth;
        ++i;
      } while (i < text.size() && depth > 0);
      if (nested != nullptr) (*nested)[key] = text.substr(start, i - start);
    } else {
      const std::size_t start = i;
      while (i < text.size() && text[i] != ',' && text[i] != '}' && !std::isspace(static_cast<unsigned char>(text[i]))) ++i;
      out[key] = text.substr(start, i - start);
    }
  }
  return out;
}

}  // namespace asaa::sim
