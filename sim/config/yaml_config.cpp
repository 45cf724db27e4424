// The non-templated half of the strict YAML archive: parsing, origins,
// --set application, scalar checks, error text, edit-distance hints.

#include "sim/config/yaml_config.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <sstream>

#include <yaml-cpp/eventhandler.h>
#include <yaml-cpp/yaml.h>

namespace asaa::config {

namespace detail {

namespace {

constexpr const char* kOriginTag = "!asaa-origin-";

/// Where a part of the tree came from.
struct Origin {
  bool is_set = false;  // false: a file (text = path); true: text = the --set string
  std::string text;
};

}  // namespace

struct TreeImpl {
  YAML::Node root;
  std::vector<Origin> origins;  // origins[0]: the tree's own file
};

struct Entry {
  std::string key;
  YAML::Node key_node;
  YAML::Node value;
  int origin = 0;
};

struct CursorImpl {
  std::shared_ptr<TreeImpl> tree;
  YAML::Node node;
  std::string path;  // full key path, e.g. "objects[2].size"
  int origin = 0;
  bool opened = false;
  std::vector<Entry> entries;  // after OpenMap
};

namespace {

std::string Quote(const std::string& s) { return "\"" + s + "\""; }

int TagOrigin(const YAML::Node& n, int inherited) {
  const std::string& tag = n.Tag();
  const std::string prefix = kOriginTag;
  if (tag.compare(0, prefix.size(), prefix) == 0) {
    return std::atoi(tag.c_str() + prefix.size());
  }
  return inherited;
}

void SetOrigin(YAML::Node* n, int origin) { n->SetTag(kOriginTag + std::to_string(origin)); }

/// "FILE:L:C: " or "--set a.b=1: ".
std::string Prefix(const TreeImpl& tree, int origin, const YAML::Mark& mark) {
  const std::size_t k = static_cast<std::size_t>(origin);
  const Origin& o = tree.origins[k < tree.origins.size() ? k : 0];
  if (o.is_set) return "--set " + o.text + ": ";
  const int line = mark.is_null() ? 1 : mark.line + 1;
  const int col = mark.is_null() ? 1 : mark.column + 1;
  return o.text + ":" + std::to_string(line) + ":" + std::to_string(col) + ": ";
}

std::string WithPath(const std::string& path, const std::string& msg) {
  return path.empty() ? msg : path + ": " + msg;
}

std::string Got(const YAML::Node& n) {
  if (!n.IsDefined() || n.IsNull()) return "null";
  if (n.IsScalar()) return Quote(n.Scalar());
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "an unknown node";
}

std::string JoinQuoted(const std::vector<std::string>& v) {
  std::string s;
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? ", " : "") + Quote(v[i]);
  return s;
}

std::size_t Levenshtein(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string UnknownKeyText(const std::string& key, const std::vector<std::string>& keys) {
  if (keys.empty()) return "unknown key (this map takes no keys)";
  std::size_t best = std::string::npos;
  std::string best_key;
  for (const auto& k : keys) {
    const std::size_t d = Levenshtein(key, k);
    if (d < best) {
      best = d;
      best_key = k;
    }
  }
  if (best <= 2 && best < key.size()) return "unknown key (did you mean " + Quote(best_key) + "?)";
  return "unknown key (valid keys: " + JoinQuoted(keys) + ")";
}

/// One step of a key path: a map key or a list index.
struct Step {
  bool is_index = false;
  std::string key;
  std::size_t index = 0;
};

/// Parses "a.b[2].c"; returns false on bad syntax.
bool ParsePath(const std::string& path, std::vector<Step>* steps) {
  steps->clear();
  std::size_t i = 0;
  const std::size_t n = path.size();
  if (n == 0) return false;
  while (i < n) {
    if (path[i] == '[') {
      const std::size_t close = path.find(']', i);
      if (close == std::string::npos || close == i + 1) return false;
      Step s;
      s.is_index = true;
      for (std::size_t j = i + 1; j < close; ++j) {
        if (path[j] < '0' || path[j] > '9') return false;
        s.index = s.index * 10 + static_cast<std::size_t>(path[j] - '0');
        if (s.index > 1000000) return false;
      }
      steps->push_back(s);
      i = close + 1;
      if (i < n && path[i] == '.') {
        ++i;
        if (i == n) return false;
      } else if (i < n && path[i] != '[') {
        return false;
      }
    } else {
      std::size_t j = i;
      while (j < n && path[j] != '.' && path[j] != '[') {
        const char c = path[j];
        const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') ||
                        (c >= '0' && c <= '9') || c == '_' || c == '-';
        if (!ok) return false;
        ++j;
      }
      if (j == i) return false;
      Step s;
      s.key = path.substr(i, j - i);
      steps->push_back(s);
      i = j;
      if (i < n && path[i] == '.') {
        ++i;
        if (i == n) return false;
      }
    }
  }
  return true;
}

std::string StepText(const std::string& so_far, const Step& s) {
  if (s.is_index) return so_far + "[" + std::to_string(s.index) + "]";
  return so_far.empty() ? s.key : so_far + "." + s.key;
}

/// The value at `key` in map `m` (no zombie insertion), or an undefined node.
bool FindKey(const YAML::Node& m, const std::string& key, YAML::Node* key_node, YAML::Node* value) {
  for (auto it = m.begin(); it != m.end(); ++it) {
    if (it->first.IsScalar() && it->first.Scalar() == key) {
      *key_node = it->first;
      *value = it->second;
      return true;
    }
  }
  return false;
}

std::string KindName(const YAML::Node& n) {
  if (n.IsScalar()) return "a scalar";
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  return "null";
}

/// The file's text, or ConfigError: cannot open, larger than
/// kMaxConfigBytes (checked before reading), or not text (a NUL byte).
std::string ReadText(const std::string& path, const std::string& cannot_open) {
  std::ifstream in(path, std::ios::binary | std::ios::ate);
  if (!in) throw ConfigError(cannot_open);
  const std::streamoff size = in.tellg();
  if (size > static_cast<std::streamoff>(kMaxConfigBytes)) {
    throw ConfigError(path + ": too large for a configuration file (" + std::to_string(size) +
                      " bytes; the limit is " + std::to_string(kMaxConfigBytes) + ")");
  }
  std::string text(static_cast<std::size_t>(std::max<std::streamoff>(size, 0)), '\0');
  in.seekg(0);
  if (size > 0 && !in.read(text.data(), size)) throw ConfigError(cannot_open);
  return text;
}

/// Throws `name:L:C: ...` at the first NUL byte: yaml-cpp would take the
/// text for UTF-16/32 and report garbled characters.
void ExpectText(const std::string& text, const std::string& name) {
  const std::size_t nul = text.find('\0');
  if (nul == std::string::npos) return;
  const std::size_t line_start = text.rfind('\n', nul);
  const std::size_t col = nul - (line_start == std::string::npos ? 0 : line_start + 1) + 1;
  const auto line = std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(nul), '\n') + 1;
  throw ConfigError(name + ":" + std::to_string(line) + ":" + std::to_string(col) +
                    ": not a text file (a NUL byte); expected UTF-8 YAML");
}

/// The root event of one document: where the parser stood.
struct DocumentProbe : YAML::EventHandler {
  bool seen = false;
  bool is_null = false;
  YAML::Mark mark = YAML::Mark::null_mark();

  void Root(const YAML::Mark& m, bool null_root) {
    if (seen) return;
    seen = true;
    is_null = null_root;
    mark = m;
  }
  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& m, YAML::anchor_t) override { Root(m, true); }
  void OnAlias(const YAML::Mark& m, YAML::anchor_t) override { Root(m, false); }
  void OnScalar(const YAML::Mark& m, const std::string&, YAML::anchor_t, const std::string&) override {
    Root(m, false);
  }
  void OnSequenceStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Root(m, false);
  }
  void OnSequenceEnd() override {}
  void OnMapStart(const YAML::Mark& m, const std::string&, YAML::anchor_t, YAML::EmitterStyle::value) override {
    Root(m, false);
  }
  void OnMapEnd() override {}
};

/// One YAML document, or YAML::ParserException. yaml-cpp 0.7 (Debian 12)
/// takes a stray ',' (", 1]") for an empty document that consumes nothing:
/// Load returns null and LoadAll loops, allocating, until memory runs out
/// (jbeder/yaml-cpp#1040, found by tools/fuzz). Its event parser, run over
/// at most three documents, shows both that (two empty roots at the same
/// place) and a second document; only then is the tree built.
YAML::Node LoadOneDocument(const std::string& text) {
  std::istringstream in(text);
  YAML::Parser parser(in);
  DocumentProbe docs[3];
  int n = 0;
  while (n < 3 && parser.HandleNextDocument(docs[n])) {
    ++n;
    if (n >= 2 && docs[n - 1].is_null && docs[n - 2].is_null && docs[n - 1].mark.pos == docs[n - 2].mark.pos) {
      throw YAML::ParserException(docs[n - 1].mark, "unexpected character here (a ',' or closing bracket "
                                                    "outside a list or map?)");
    }
  }
  if (n >= 2) throw YAML::ParserException(docs[1].mark, "more than one document");
  return n == 0 ? YAML::Node(YAML::NodeType::Null) : YAML::Load(text);
}

/// Parses one YAML document; throws ConfigError with `name:L:C: malformed YAML`.
YAML::Node ParseDocument(const std::string& text, const std::string& name) {
  ExpectText(text, name);
  try {
    return LoadOneDocument(text);
  } catch (const YAML::Exception& e) {
    const int line = e.mark.is_null() ? 1 : e.mark.line + 1;
    const int col = e.mark.is_null() ? 1 : e.mark.column + 1;
    throw ConfigError(name + ":" + std::to_string(line) + ":" + std::to_string(col) +
                      ": malformed YAML: " + e.msg);
  }
}

bool ParseDoubleText(const std::string& s, double* v) {
  if (s.empty()) return false;
  const char c0 = s[0];
  if (!((c0 >= '0' && c0 <= '9') || c0 == '-' || c0 == '+' || c0 == '.')) return false;
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size()) return false;
  if (!std::isfinite(d)) return false;
  *v = d;
  return true;
}

bool ParseIntText(const std::string& s, long long* v) {
  if (s.empty()) return false;
  std::size_t i = (s[0] == '-' || s[0] == '+') ? 1 : 0;
  if (i == s.size()) return false;
  for (std::size_t j = i; j < s.size(); ++j) {
    if (s[j] < '0' || s[j] > '9') return false;
  }
  errno = 0;
  char* end = nullptr;
  const long long x = std::strtoll(s.c_str(), &end, 10);
  if (errno == ERANGE || end != s.c_str() + s.size()) return false;
  *v = x;
  return true;
}

}  // namespace

// ---- Cursor -------------------------------------------------------------

namespace {

[[noreturn]] void Fail(const CursorImpl& c, const std::string& msg) {
  throw ConfigError(Prefix(*c.tree, c.origin, c.node.Mark()) + WithPath(c.path, msg));
}

std::string Expected(const Check& check, const std::string& what, const YAML::Node& n) {
  return "expected " + check.Describe(what) + ", got " + Got(n);
}

}  // namespace

Cursor Cursor::At(const YamlTree& tree, const std::string& key_path) {
  Cursor c;
  c.impl_ = std::make_shared<CursorImpl>();
  c.impl_->tree = tree.impl_;
  c.impl_->node = tree.impl_->root;
  c.impl_->origin = TagOrigin(tree.impl_->root, 0);
  if (key_path.empty()) return c;
  std::vector<Step> steps;
  if (!ParsePath(key_path, &steps)) throw ConfigError("bad key path " + Quote(key_path));
  std::string so_far;
  for (const Step& s : steps) {
    CursorImpl& ci = *c.impl_;
    const std::string next = StepText(so_far, s);
    YAML::Node child;
    if (s.is_index) {
      if (!ci.node.IsSequence() || s.index >= ci.node.size()) Fail(ci, WithPath(next, "not found"));
      child = ci.node[s.index];
    } else {
      YAML::Node key_node;
      if (!ci.node.IsMap() || !FindKey(ci.node, s.key, &key_node, &child)) {
        throw ConfigError(Prefix(*ci.tree, ci.origin, ci.node.Mark()) + next + ": missing required key");
      }
    }
    ci.origin = TagOrigin(child, ci.origin);
    ci.node.reset(child);  // rebind (plain assignment would overwrite the tree)
    ci.path = next;
    so_far = next;
  }
  return c;
}

double Cursor::ReadDouble(const Check& check) const {
  const CursorImpl& c = *impl_;
  double v = 0.0;
  if (!c.node.IsScalar() || !ParseDoubleText(c.node.Scalar(), &v) || !check.Admits(v)) {
    Fail(c, Expected(check, "a number", c.node));
  }
  return v;
}

int Cursor::ReadInt(const Check& check) const {
  const CursorImpl& c = *impl_;
  long long v = 0;
  if (!c.node.IsScalar() || !ParseIntText(c.node.Scalar(), &v) || v < INT_MIN || v > INT_MAX ||
      !check.Admits(static_cast<double>(v))) {
    Fail(c, Expected(check, "an integer", c.node));
  }
  return static_cast<int>(v);
}

bool Cursor::ReadBool(const Check& /*check*/) const {
  const CursorImpl& c = *impl_;
  if (c.node.IsScalar()) {
    const std::string& s = c.node.Scalar();
    if (s == "true" || s == "True" || s == "TRUE") return true;
    if (s == "false" || s == "False" || s == "FALSE") return false;
  }
  Fail(c, "expected true or false, got " + Got(c.node));
}

std::string Cursor::ReadString(const Check& check) const {
  const CursorImpl& c = *impl_;
  const bool ok = c.node.IsScalar();
  const std::string s = ok ? c.node.Scalar() : std::string();
  if (!check.one_of.empty()) {
    if (!ok || std::find(check.one_of.begin(), check.one_of.end(), s) == check.one_of.end()) {
      Fail(c, "expected one of " + JoinQuoted(check.one_of) + ", got " + Got(c.node));
    }
  } else if (!ok) {
    Fail(c, "expected a string, got " + Got(c.node));
  }
  return s;
}

bool Cursor::IsNull() const { return impl_->node.IsNull(); }

std::size_t Cursor::ListSize(const std::string& what) const {
  const CursorImpl& c = *impl_;
  if (c.node.IsNull()) return 0;
  if (!c.node.IsSequence()) Fail(c, "expected a list of " + what + ", got " + Got(c.node));
  return c.node.size();
}

void Cursor::ExpectList(std::size_t n, const std::string& what) const {
  const CursorImpl& c = *impl_;
  const std::string expected = "expected a list of " + std::to_string(n) + " " + what;
  if (!c.node.IsSequence()) Fail(c, expected + ", got " + Got(c.node));
  if (c.node.size() != n) Fail(c, expected + ", got " + std::to_string(c.node.size()));
}

Cursor Cursor::Element(std::size_t i) const {
  const CursorImpl& c = *impl_;
  Cursor e;
  e.impl_ = std::make_shared<CursorImpl>();
  e.impl_->tree = c.tree;
  e.impl_->node = c.node[i];
  e.impl_->origin = TagOrigin(e.impl_->node, c.origin);
  e.impl_->path = c.path + "[" + std::to_string(i) + "]";
  return e;
}

void Cursor::OpenMap(const std::vector<std::string>& keys) {
  CursorImpl& c = *impl_;
  c.opened = true;
  c.entries.clear();
  if (c.node.IsNull()) return;
  if (!c.node.IsMap()) Fail(c, "expected a map, got " + Got(c.node));
  for (auto it = c.node.begin(); it != c.node.end(); ++it) {
    Entry e;
    e.key_node = it->first;
    e.value = it->second;
    // a key created by --set carries the tag; otherwise the key is the file's
    const int key_origin = TagOrigin(e.key_node, c.origin);
    if (!e.key_node.IsScalar()) {
      throw ConfigError(Prefix(*c.tree, key_origin, e.key_node.Mark()) +
                        WithPath(c.path, "keys must be plain strings, got " + Got(e.key_node)));
    }
    e.key = e.key_node.Scalar();
    const std::string path = c.path.empty() ? e.key : c.path + "." + e.key;
    for (const Entry& prev : c.entries) {
      if (prev.key == e.key) {
        throw ConfigError(Prefix(*c.tree, key_origin, e.key_node.Mark()) + path +
                          ": duplicate key (first at line " +
                          std::to_string(prev.key_node.Mark().line + 1) + ")");
      }
    }
    if (std::find(keys.begin(), keys.end(), e.key) == keys.end()) {
      throw ConfigError(Prefix(*c.tree, key_origin, e.key_node.Mark()) + path + ": " +
                        UnknownKeyText(e.key, keys));
    }
    e.origin = TagOrigin(e.value, key_origin);
    c.entries.push_back(e);
  }
}

bool Cursor::Child(const std::string& key, Cursor* out) const {
  const CursorImpl& c = *impl_;
  for (const Entry& e : c.entries) {
    if (e.key != key) continue;
    out->impl_ = std::make_shared<CursorImpl>();
    out->impl_->tree = c.tree;
    out->impl_->node = e.value;
    out->impl_->origin = e.origin;
    out->impl_->path = c.path.empty() ? key : c.path + "." + key;
    return true;
  }
  return false;
}

void Cursor::Throw(const std::string& message) const { Fail(*impl_, message); }

void Cursor::ThrowMissing(const std::string& key) const {
  const CursorImpl& c = *impl_;
  throw ConfigError(Prefix(*c.tree, c.origin, c.node.Mark()) +
                    (c.path.empty() ? key : c.path + "." + key) + ": missing required key");
}

// ---- Emitter ------------------------------------------------------------

struct EmitterImpl {
  YAML::Emitter e;
};

Emitter::Emitter() : impl_(std::make_unique<EmitterImpl>()) {}
Emitter::~Emitter() = default;
void Emitter::BeginMap() { impl_->e << YAML::BeginMap; }
void Emitter::EndMap() { impl_->e << YAML::EndMap; }
void Emitter::BeginSeq(bool flow) {
  if (flow) impl_->e << YAML::Flow;
  impl_->e << YAML::BeginSeq;
}
void Emitter::EndSeq() { impl_->e << YAML::EndSeq; }
void Emitter::Key(const std::string& key) { impl_->e << YAML::Key << key << YAML::Value; }
void Emitter::Double(double v) { impl_->e << FormatDouble(v); }
void Emitter::Int(int v) { impl_->e << std::to_string(v); }
void Emitter::Bool(bool v) { impl_->e << (v ? "true" : "false"); }
void Emitter::String(const std::string& v) { impl_->e << YAML::DoubleQuoted << v; }
void Emitter::Null() { impl_->e << YAML::Null; }
std::string Emitter::str() const { return impl_->e.c_str(); }

std::string FormatDouble(double v) {
  if (std::isnan(v)) return ".nan";
  if (std::isinf(v)) return v > 0 ? ".inf" : "-.inf";
  char buf[64];
  int p = 1;  // shortest number of significant digits that round-trips
  for (; p <= 17; ++p) {
    std::snprintf(buf, sizeof(buf), "%.*e", p - 1, v);
    if (std::strtod(buf, nullptr) == v) break;
  }
  std::string s = buf;
  const int exponent = std::atoi(s.c_str() + s.find('e') + 1);
  if (exponent > -5 && exponent < 16) {  // plain positional notation, e.g. 10.0, 0.001
    std::snprintf(buf, sizeof(buf), "%.*f", std::max(p - 1 - exponent, 0), v);
    if (std::strtod(buf, nullptr) == v) s = buf;
  } else {
    std::snprintf(buf, sizeof(buf), "%.*g", p, v);  // 8.54858e-06, 1e+21
    s = buf;
  }
  if (s.find_first_of(".e") == std::string::npos) s += ".0";
  return s;
}

}  // namespace detail

// ---- YamlTree -----------------------------------------------------------

using detail::Origin;

std::string ReadConfigFile(const std::string& path) {
  std::string text = detail::ReadText(path, path + ": cannot open file");
  // a byte-order mark: UTF-8's is skipped; the others are refused (yaml-cpp
  // would read the file as UTF-16 or UTF-32 and report nonsense)
  auto starts = [&](const char* bom, std::size_t n) { return text.size() >= n && text.compare(0, n, bom, n) == 0; };
  static const struct {
    const char* bytes;
    std::size_t n;
    const char* name;
  } kBoms[] = {{"\x00\x00\xFE\xFF", 4, "UTF-32 BE"}, {"\xFF\xFE\x00\x00", 4, "UTF-32 LE"},
               {"\xFE\xFF", 2, "UTF-16 BE"}, {"\xFF\xFE", 2, "UTF-16 LE"}};
  for (const auto& b : kBoms) {
    if (starts(b.bytes, b.n))
      throw ConfigError(path + ": starts with a " + b.name + " byte-order mark; expected UTF-8 text (save it as UTF-8)");
  }
  if (starts("\xEF\xBB\xBF", 3)) text.erase(0, 3);
  return text;
}

std::string KeyLocation(const YamlTree& tree, const std::string& key_path) {
  // found through the loader's own error text
  try {
    const detail::Cursor c = detail::Cursor::At(tree, key_path);
    c.ExpectList(std::size_t{1} << 40, "x");  // always fails, with the location
  } catch (const ConfigError& e) {
    const std::string w = e.what();
    const std::size_t k = w.find(key_path + ": ");
    if (k != std::string::npos && w.compare(0, 6, "--set ") != 0) return w.substr(0, k);
    if (w.compare(0, 6, "--set ") == 0) {
      const std::size_t c = w.find(": ");
      if (c != std::string::npos) return w.substr(0, c + 2);
    }
  }
  return tree.source_name() + ": ";
}

YamlTree YamlTree::FromFile(const std::string& path) { return FromString(ReadConfigFile(path), path); }

YamlTree YamlTree::FromString(const std::string& text, const std::string& source_name) {
  YamlTree t;
  t.impl_ = std::make_shared<detail::TreeImpl>();
  t.impl_->root = detail::ParseDocument(text, source_name);
  t.impl_->origins.push_back(Origin{false, source_name});
  return t;
}

const std::string& YamlTree::source_name() const { return impl_->origins.at(0).text; }

void YamlTree::ApplySets(const std::vector<std::string>& sets, const std::string& key_prefix) {
  using detail::Step;
  for (const std::string& full : sets) {
    const std::string head = "--set " + full + ": ";
    if (full.size() > kMaxSetBytes) {
      throw ConfigError("--set " + full.substr(0, 40) + "...: too long (" + std::to_string(full.size()) +
                        " bytes; the limit is " + std::to_string(kMaxSetBytes) + ")");
    }
    if (full.compare(0, key_prefix.size(), key_prefix) != 0) {
      throw ConfigError(head + "expected a key path starting with " + detail::Quote(key_prefix));
    }
    if (full.find('\0') != std::string::npos) throw ConfigError(head + "a NUL byte; expected text");
    const std::string set = full.substr(key_prefix.size());
    const std::size_t eq = set.find('=');
    if (eq == std::string::npos) throw ConfigError(head + "expected key.path=value");
    const std::string path = set.substr(0, eq);
    std::vector<Step> steps;
    if (!detail::ParsePath(path, &steps)) {
      throw ConfigError(head + "bad key path " + detail::Quote(path) +
                        " (expected names and [index] joined by '.')");
    }
    if (steps.front().is_index) throw ConfigError(head + "a key path starts with a key, not an index");
    YAML::Node value;
    try {
      value = detail::LoadOneDocument(set.substr(eq + 1));
    } catch (const YAML::Exception& e) {
      throw ConfigError(head + "malformed YAML value: " + e.msg);
    }
    const int origin = static_cast<int>(impl_->origins.size());
    impl_->origins.push_back(Origin{true, full});
    detail::SetOrigin(&value, origin);

    if (impl_->root.IsNull()) impl_->root = YAML::Node(YAML::NodeType::Map);
    YAML::Node node = impl_->root;
    std::string so_far;
    for (std::size_t i = 0; i < steps.size(); ++i) {
      const Step& s = steps[i];
      const bool last = i + 1 == steps.size();
      const std::string here = detail::StepText(so_far, s);
      // a missing intermediate node becomes a list when the next step is an index
      const YAML::NodeType::value next_kind =
          !last && steps[i + 1].is_index ? YAML::NodeType::Sequence : YAML::NodeType::Map;
      if (!s.is_index) {
        if (!node.IsMap()) {
          throw ConfigError(head + (so_far.empty() ? std::string("document") : so_far) + ": is " +
                            detail::KindName(node) + ", not a map, so it has no key " +
                            detail::Quote(s.key));
        }
        YAML::Node key_node, child;
        if (detail::FindKey(node, s.key, &key_node, &child)) {
          if (last) {
            child = value;  // replaces the value inside the tree
          } else if (child.IsNull()) {
            YAML::Node m(next_kind);
            detail::SetOrigin(&m, origin);
            child = m;
          }
        } else {
          YAML::Node k(s.key);
          detail::SetOrigin(&k, origin);
          if (last) {
            child = value;
          } else {
            child = YAML::Node(next_kind);
            detail::SetOrigin(&child, origin);
          }
          node[k] = child;
        }
        node.reset(child);  // rebind, not assign
      } else {
        if (!node.IsSequence()) {
          throw ConfigError(head + so_far + ": is " + detail::KindName(node) +
                            ", not a list, so it has no element [" + std::to_string(s.index) + "]");
        }
        const std::size_t size = node.size();
        if (s.index > size) {
          throw ConfigError(head + here + ": index out of range (the list has " +
                            std::to_string(size) + " elements)");
        }
        YAML::Node child;
        if (s.index == size) {  // append
          child = last ? value : YAML::Node(next_kind);
          if (!last) detail::SetOrigin(&child, origin);
          node.push_back(child);
        } else {
          const YAML::Node& cnode = node;
          child = cnode[s.index];
          if (last) child = value;  // replaces the element inside the tree
        }
        node.reset(child);
      }
      so_far = here;
    }
  }
}

std::string YamlTree::IncludeFile(const std::string& key_path, const std::string& base_dir) {
  std::vector<detail::Step> steps;
  if (!detail::ParsePath(key_path, &steps)) throw ConfigError("bad key path " + detail::Quote(key_path));
  YAML::Node node = impl_->root;
  int origin = detail::TagOrigin(node, 0);
  for (const auto& s : steps) {
    YAML::Node child;
    if (s.is_index) {
      if (!node.IsSequence() || s.index >= node.size()) return "";
      const YAML::Node& cnode = node;
      child = cnode[s.index];
    } else {
      YAML::Node key_node;
      if (!node.IsMap() || !detail::FindKey(node, s.key, &key_node, &child)) return "";
    }
    origin = detail::TagOrigin(child, origin);
    node.reset(child);
  }
  if (!node.IsScalar()) return "";
  std::string file = node.Scalar();
  if (!base_dir.empty() && !file.empty() && file[0] != '/') file = base_dir + "/" + file;
  const std::string text = detail::ReadText(file, detail::Prefix(*impl_, origin, node.Mark()) + key_path +
                                                     ": cannot open file " + detail::Quote(file));
  YAML::Node sub = detail::ParseDocument(text, file);
  if (sub.IsNull()) sub = YAML::Node(YAML::NodeType::Map);
  const int file_origin = static_cast<int>(impl_->origins.size());
  impl_->origins.push_back(Origin{false, file});
  detail::SetOrigin(&sub, file_origin);
  node = sub;  // assignment: replaces the string inside the tree
  return file;
}

}  // namespace asaa::config
