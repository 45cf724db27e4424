#pragma once
// The one strict YAML configuration mechanism (Drake's LoadYamlFile).
//
// A config is a plain struct with `template <class A> void Serialize(A* a)`
// that calls `a->Visit("key", &field, Check()...)` once per field (see
// core/serialize.hpp). Three archives walk it:
//   LoadArchive    YAML tree -> struct, strict: unknown keys, duplicate keys,
//                  wrong types, out-of-range values, missing Required keys and
//                  malformed YAML all throw ConfigError naming
//                  `FILE:LINE:COL: key.path: expected ..., got ...`.
//   DumpArchive    struct -> YAML, every field, doubles round-trip exactly.
//   KeyCollector   the keys of one struct level (unknown-key check, hints).
// `--set key.path=value` strings are applied to the YAML tree before loading
// (value parsed as YAML), so they get the same validation; errors caused by
// an override start with `--set key.path=value: ` instead of the file.
//
// yaml-cpp stays in yaml_config.cpp: the header only sees opaque cursors.

#include <array>
#include <cstddef>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <tuple>
#include <type_traits>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "core/serialize.hpp"

namespace asaa::config {

/// Any configuration problem; what() is the full user-facing message.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

/// Bounds of scale: a configuration file (or a run's config.yaml) is at
/// most 2 MiB, refused before it is read (yaml-cpp needs about 100 bytes of
/// memory per byte of text); one --set string at most 64 KiB.
inline constexpr std::size_t kMaxConfigBytes = 2u << 20;
inline constexpr std::size_t kMaxSetBytes = 64u << 10;

/// A configuration file's text; ConfigError `FILE: cannot open file` or
/// `FILE: too large for a configuration file (...)`.
std::string ReadConfigFile(const std::string& path);

namespace detail {
struct TreeImpl;
struct CursorImpl;
struct EmitterImpl;
}  // namespace detail

/// A parsed YAML document that remembers where each part came from (file or
/// --set string), so errors can name the origin. Cheap to copy (shared).
class YamlTree {
 public:
  /// Parses a file; throws ConfigError (`FILE: cannot open file`,
  /// `FILE:L:C: malformed YAML: ...`).
  static YamlTree FromFile(const std::string& path);
  /// Parses text; `source_name` stands for the file name in messages.
  static YamlTree FromString(const std::string& text, const std::string& source_name);

  /// Applies `key.path=value` overrides in order (value parsed as YAML; list
  /// elements as `objects[2].radius=0.3`; index == size appends). Missing
  /// intermediate maps are created; validation happens at load time.
  /// With `key_prefix` (e.g. "world."), every set starts with it and is
  /// applied without it to this tree, which is the prefix's sub-tree;
  /// messages quote the set in full.
  void ApplySets(const std::vector<std::string>& sets, const std::string& key_prefix = "");

  /// When the value at `key_path` is a string, treats it as a file name
  /// (relative names resolved against `base_dir`, or the working directory
  /// when empty), parses that file and puts its tree in place of the string;
  /// errors inside it then name that file. Returns the resolved file name, or
  /// "" when the key is absent or already a map (inline). Call before
  /// ApplySets so `--set world.x=...` reaches the included tree.
  std::string IncludeFile(const std::string& key_path, const std::string& base_dir = "");

  /// The source name given at construction (the file path).
  [[nodiscard]] const std::string& source_name() const;

  std::shared_ptr<detail::TreeImpl> impl_;
};

namespace detail {

/// One node of a YamlTree with its key path and origin (used by LoadArchive).
class Cursor {
 public:
  Cursor() = default;
  /// The node at `key_path` ("" = root); throws when a path element is absent.
  static Cursor At(const YamlTree& tree, const std::string& key_path);

  // scalars: parse and check, or throw ConfigError
  [[nodiscard]] double ReadDouble(const Check& check) const;
  [[nodiscard]] int ReadInt(const Check& check) const;
  [[nodiscard]] bool ReadBool(const Check& check) const;
  [[nodiscard]] std::string ReadString(const Check& check) const;
  /// True for `null`, `~` or an empty value.
  [[nodiscard]] bool IsNull() const;

  // lists. `what` names the elements in messages, e.g. "numbers".
  /// Number of elements; throws unless a list (null counts as empty).
  [[nodiscard]] std::size_t ListSize(const std::string& what) const;
  /// Throws unless a list of exactly n elements.
  void ExpectList(std::size_t n, const std::string& what) const;
  [[nodiscard]] Cursor Element(std::size_t i) const;

  // maps
  /// Throws unless a map (null counts as empty) whose keys are unique scalars
  /// taken from `keys` (unknown key: suggestion by edit distance).
  void OpenMap(const std::vector<std::string>& keys);
  /// The child at `key` of an opened map; false when the key is absent.
  bool Child(const std::string& key, Cursor* out) const;
  [[noreturn]] void ThrowMissing(const std::string& key) const;
  /// Throws ConfigError "FILE:LINE:COL: key.path: message" at this node.
  [[noreturn]] void Throw(const std::string& message) const;

 private:
  std::shared_ptr<CursorImpl> impl_;
};

/// Thin wrapper of YAML::Emitter.
class Emitter {
 public:
  Emitter();
  ~Emitter();
  Emitter(const Emitter&) = delete;
  Emitter& operator=(const Emitter&) = delete;
  void BeginMap();
  void EndMap();
  void BeginSeq(bool flow);
  void EndSeq();
  void Key(const std::string& key);
  void Double(double v);
  void Int(int v);
  void Bool(bool v);
  void String(const std::string& v);
  void Null();
  [[nodiscard]] std::string str() const;

 private:
  std::unique_ptr<EmitterImpl> impl_;
};

/// Shortest decimal text that parses back to exactly `v` (always has a '.'
/// or an exponent, e.g. "1.0", "8.54858e-06").
std::string FormatDouble(double v);

// ---- type traits --------------------------------------------------------

struct SerializeProbe {
  template <class T>
  void Visit(const std::string&, T*, const Check& = Check()) {}
  template <class T>
  void Order(const std::string&, const T&, const std::string&, const T&, bool = false) {}
  void Limit(const std::string&, double, double, const std::string&) {}
};

template <class T, class = void>
struct HasSerialize : std::false_type {};
template <class T>
struct HasSerialize<T, std::void_t<decltype(std::declval<T&>().Serialize(
                           static_cast<SerializeProbe*>(nullptr)))>>
    : std::true_type {};

template <class T>
struct IsStdVector : std::false_type {};
template <class T, class A>
struct IsStdVector<std::vector<T, A>> : std::true_type {};

template <class T>
struct IsStdArray : std::false_type {};
template <class T, std::size_t N>
struct IsStdArray<std::array<T, N>> : std::true_type {};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

template <class T>
struct IsFixedVector : std::false_type {};
template <int N>
struct IsFixedVector<Eigen::Matrix<double, N, 1>> : std::true_type {};

/// lo before hi: lo < hi (or <=), per component for vectors.
template <class T>
bool InOrder(const T& lo, const T& hi, bool allow_equal) {
  if constexpr (IsFixedVector<T>::value) {
    for (int i = 0; i < T::RowsAtCompileTime; ++i)
      if (!InOrder(lo[i], hi[i], allow_equal)) return false;
    return true;
  } else {
    return allow_equal ? lo <= hi : lo < hi;
  }
}

/// A value as messages show it.
template <class T>
std::string ValueText(const T& v) {
  if constexpr (IsFixedVector<T>::value) {
    std::string out = "[";
    for (int i = 0; i < T::RowsAtCompileTime; ++i) out += (i ? ", " : "") + FormatDouble(v[i]);
    return out + "]";
  } else {
    return FormatDouble(static_cast<double>(v));
  }
}
/// Plural noun for a list of T in messages ("numbers", "lists of 3 numbers").
template <class T>
std::string Plural() {
  if constexpr (std::is_same_v<T, double>) {
    return "numbers";
  } else if constexpr (std::is_same_v<T, int>) {
    return "integers";
  } else if constexpr (std::is_same_v<T, bool>) {
    return "booleans";
  } else if constexpr (std::is_same_v<T, std::string> || IsNamedEnum<T>::value) {
    return "strings";
  } else if constexpr (IsFixedVector<T>::value) {
    return "lists of " + std::to_string(T::RowsAtCompileTime) + " numbers";
  } else if constexpr (IsOptional<T>::value) {
    return Plural<typename T::value_type>() + " or nulls";
  } else if constexpr (IsStdArray<T>::value) {
    return "lists of " + std::to_string(std::tuple_size<T>::value) + " " +
           Plural<typename T::value_type>();
  } else if constexpr (IsStdVector<T>::value) {
    return "lists of " + Plural<typename T::value_type>();
  } else {
    return "maps";
  }
}

}  // namespace detail

/// Records the keys of one struct level.
class KeyCollector {
 public:
  template <class T>
  void Visit(const std::string& name, T* /*field*/, const Check& /*check*/ = Check()) {
    keys.push_back(name);
  }
  template <class T>
  void Order(const std::string&, const T&, const std::string&, const T&, bool = false) {}
  void Limit(const std::string&, double, double, const std::string&) {}
  std::vector<std::string> keys;
};

/// The keys Serialize visits at the top level of T.
template <class T>
std::vector<std::string> KeysOf(T* value) {
  KeyCollector c;
  value->Serialize(&c);
  return c.keys;
}

/// Loads one opened map (a struct level) from a cursor.
class LoadArchive {
 public:
  explicit LoadArchive(detail::Cursor map) : map_(std::move(map)) {}

  template <class T>
  void Visit(const std::string& name, T* field, const Check& check = Check()) {
    detail::Cursor child;
    if (!map_.Child(name, &child)) {
      if (check.required) map_.ThrowMissing(name);
      return;  // absent: keep the default
    }
    Read(child, field, check);
  }

  /// A cross-field check, declared once in Serialize after both fields:
  /// lo_key's value below hi_key's (or equal when allow_equal; per component
  /// for vectors). Throws at hi_key (or lo_key, or the map) naming both.
  template <class T>
  void Order(const std::string& lo_key, const T& lo, const std::string& hi_key, const T& hi,
             bool allow_equal = false) {
    if (detail::InOrder(lo, hi, allow_equal)) return;
    const std::string rule = std::string(allow_equal ? "at least " : "above ") + lo_key + " (" +
                             detail::ValueText(lo) + ")";
    detail::Cursor at;
    if (map_.Child(hi_key, &at)) at.Throw("expected " + rule + ", got " + detail::ValueText(hi));
    if (!map_.Child(lo_key, &at)) map_.Throw(hi_key + ": expected " + rule + ", got " + detail::ValueText(hi));
    at.Throw(std::string("expected ") + (allow_equal ? "at most " : "below ") + hi_key + " (" + detail::ValueText(hi) + "), got " + detail::ValueText(lo));
  }

  /// A bound on a quantity that spans fields (e.g. the pedestrians of all
  /// groups), declared once in Serialize after them: value at most max.
  /// Throws at key (or the map) naming `what`.
  void Limit(const std::string& key, double value, double max, const std::string& what) {
    if (value <= max) return;
    auto text = [](double v) {  // counts as integers
      return v == static_cast<double>(static_cast<long long>(v)) ? std::to_string(static_cast<long long>(v))
                                                                 : detail::FormatDouble(v);
    };
    const std::string msg = "expected at most " + text(max) + " " + what + ", got " + text(value);
    detail::Cursor at;
    if (map_.Child(key, &at)) at.Throw(msg);
    map_.Throw(key + ": " + msg);
  }

  /// Reads any supported type from a cursor.
  template <class T>
  static void Read(const detail::Cursor& c, T* field, const Check& check) {
    if constexpr (std::is_same_v<T, double>) {
      *field = c.ReadDouble(check);
    } else if constexpr (std::is_same_v<T, int>) {
      *field = c.ReadInt(check);
    } else if constexpr (std::is_same_v<T, bool>) {
      *field = c.ReadBool(check);
    } else if constexpr (std::is_same_v<T, std::string>) {
      *field = c.ReadString(check);
    } else if constexpr (IsNamedEnum<T>::value) {
      Check named = check;
      named.one_of = NamesOf<T>();
      const std::string name = c.ReadString(named);
      for (std::size_t i = 0; i < named.one_of.size(); ++i)
        if (named.one_of[i] == name) *field = static_cast<T>(i);
    } else if constexpr (detail::IsOptional<T>::value) {
      // null: not set (the field's meaning says what stands in)
      if (c.IsNull()) {
        field->reset();
      } else {
        typename T::value_type v{};
        try {
          Read(c, &v, check);
        } catch (const ConfigError& e) {  // say that null is taken too
          std::string m = e.what();
          const std::size_t at = m.find(": expected ");
          if (at != std::string::npos) m.insert(at + 11, "null or ");
          throw ConfigError(m);
        }
        *field = v;
      }
    } else if constexpr (detail::IsFixedVector<T>::value) {
      constexpr int n = T::RowsAtCompileTime;
      c.ExpectList(n, "numbers");
      T out;
      for (int i = 0; i < n; ++i) out[i] = c.Element(static_cast<std::size_t>(i)).ReadDouble(check);
      *field = out;
    } else if constexpr (detail::IsStdArray<T>::value) {
      using E = typename T::value_type;
      constexpr std::size_t n = std::tuple_size<T>::value;
      c.ExpectList(n, detail::Plural<E>());
      T out{};
      for (std::size_t i = 0; i < n; ++i) Read(c.Element(i), &out[i], check);
      *field = out;
    } else if constexpr (detail::IsStdVector<T>::value) {
      using E = typename T::value_type;
      const std::size_t n = c.ListSize(detail::Plural<E>());
      T out(n);
      for (std::size_t i = 0; i < n; ++i) {
        if constexpr (std::is_same_v<E, bool>) {  // std::vector<bool> has no bool&
          bool b = false;
          Read(c.Element(i), &b, check);
          out[i] = b;
        } else {
          Read(c.Element(i), &out[i], check);
        }
      }
      *field = std::move(out);
    } else {
      static_assert(detail::HasSerialize<T>::value,
                    "config field type must be double, int, bool, std::string, a named enum, Eigen "
                    "vector, std::array, std::vector, std::optional or a struct with Serialize");
      detail::Cursor map = c;
      T out{};
      map.OpenMap(KeysOf(&out));
      LoadArchive sub(map);
      out.Serialize(&sub);
      *field = std::move(out);
    }
  }

 private:
  detail::Cursor map_;
};

/// Writes every field of a struct level.
class DumpArchive {
 public:
  explicit DumpArchive(detail::Emitter* e) : e_(e) {}

  template <class T>
  void Visit(const std::string& name, T* field, const Check& /*check*/ = Check()) {
    e_->Key(name);
    Write(*field);
  }
  template <class T>
  void Order(const std::string&, const T&, const std::string&, const T&, bool = false) {}
  void Limit(const std::string&, double, double, const std::string&) {}

  template <class T>
  void Write(const T& v) {
    if constexpr (std::is_same_v<T, double>) {
      e_->Double(v);
    } else if constexpr (std::is_same_v<T, int>) {
      e_->Int(v);
    } else if constexpr (std::is_same_v<T, bool>) {
      e_->Bool(v);
    } else if constexpr (std::is_same_v<T, std::string>) {
      e_->String(v);
    } else if constexpr (IsNamedEnum<T>::value) {
      e_->String(NameOf(v));
    } else if constexpr (detail::IsOptional<T>::value) {
      if (v) {
        Write(*v);
      } else {
        e_->Null();
      }
    } else if constexpr (detail::IsFixedVector<T>::value) {
      e_->BeginSeq(true);
      for (int i = 0; i < T::RowsAtCompileTime; ++i) e_->Double(v[i]);
      e_->EndSeq();
    } else if constexpr (detail::IsStdArray<T>::value || detail::IsStdVector<T>::value) {
      using E = typename T::value_type;
      constexpr bool flow = std::is_arithmetic_v<E> || std::is_same_v<E, std::string> ||
                            detail::IsFixedVector<E>::value;
      e_->BeginSeq(flow);
      for (const auto& x : v) Write(x);
      e_->EndSeq();
    } else {
      T copy = v;  // Serialize is non-const
      e_->BeginMap();
      copy.Serialize(this);
      e_->EndMap();
    }
  }

 private:
  detail::Emitter* e_;
};

/// "FILE:LINE:COL: " of the node at key_path (for an error about it), "--set
/// K=V: " when a --set wrote it, or "FILE: " when it cannot be located.
std::string KeyLocation(const YamlTree& tree, const std::string& key_path);

/// Loads the sub-tree at `key_path` ("" = the whole document, "world" = the
/// map under `world:`) into *out, strictly. Keys absent keep *out's values.
template <class T>
void LoadYamlNode(const YamlTree& tree, const std::string& key_path, T* out) {
  detail::Cursor map = detail::Cursor::At(tree, key_path);
  map.OpenMap(KeysOf(out));
  LoadArchive a(map);
  out->Serialize(&a);
}

/// Loads a YAML file into a T (defaults for absent keys), after `sets`
/// (each starting with `key_prefix`, see YamlTree::ApplySets).
template <class T>
T LoadYamlFile(const std::string& path, const std::vector<std::string>& sets = {},
               const std::string& key_prefix = "") {
  YamlTree tree = YamlTree::FromFile(path);
  tree.ApplySets(sets, key_prefix);
  T out{};
  LoadYamlNode(tree, "", &out);
  return out;
}

/// Same as LoadYamlFile for text; `source_name` stands for the file name.
template <class T>
T LoadYamlString(const std::string& text, const std::string& source_name,
                 const std::vector<std::string>& sets = {}, const std::string& key_prefix = "") {
  YamlTree tree = YamlTree::FromString(text, source_name);
  tree.ApplySets(sets, key_prefix);
  T out{};
  LoadYamlNode(tree, "", &out);
  return out;
}

/// Every field of `value` as a YAML document; LoadYamlString of it gives
/// back identical fields.
template <class T>
std::string DumpYaml(const T& value) {
  detail::Emitter e;
  DumpArchive a(&e);
  a.Write(value);
  return e.str() + "\n";
}

}  // namespace asaa::config
