#pragma once
// The one-key-per-parameter check: every byte of a parameter struct belongs
// to a field its Serialize visits, padding aside. A field that is not a key
// (a value some resolve step writes after loading) leaves a hole between the
// visited fields, or after them, and is reported with the keys around it.
//
// Padding is recognised by the layout rule (a field starts at the first
// offset of its alignment after the one before it), with one allowance: a
// struct whose fields Serialize visits one by one (ScenarioConfig visits the
// fields of its `robot` member) may end in tail padding below the next
// field's 8-byte boundary. So a hidden field of 8 bytes or more is always
// found; a hidden bool or int can only hide where padding would be anyway.

#include <algorithm>
#include <cstddef>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

#include "sim/config/yaml_config.hpp"

namespace asaa::testing {

/// The holes found in T's layout and the layouts of the structs it holds
/// (as members, in lists and in optionals), "" when there is none.
template <class T>
std::vector<std::string> SchemaHoles(T* value, const std::string& path = "");

namespace detail {

struct FieldSpan {
  std::size_t offset, size, align;
  std::string key;
};

class LayoutArchive {
 public:
  LayoutArchive(const void* base, std::string path, std::vector<std::string>* holes)
      : base_(static_cast<const char*>(base)), path_(std::move(path)), holes_(holes) {}

  template <class T>
  void Visit(const std::string& name, T* field, const Check& /*check*/ = Check()) {
    const std::string key = path_.empty() ? name : path_ + "." + name;
    spans_.push_back({static_cast<std::size_t>(reinterpret_cast<const char*>(field) - base_), sizeof(T),
                      alignof(T), key});
    Nested(field, key);
  }
  template <class T>
  void Order(const std::string&, const T&, const std::string&, const T&, bool = false) {}
  void Limit(const std::string&, double, double, const std::string&) {}

  /// The holes among the recorded spans of a struct of `size` and `align`.
  void Finish(std::size_t size, std::size_t align) {
    std::sort(spans_.begin(), spans_.end(), [](const FieldSpan& a, const FieldSpan& b) { return a.offset < b.offset; });
    std::size_t end = 0;
    std::string before = "(start)";
    for (const FieldSpan& s : spans_) {
      if (s.offset > end && !IsPadding(end, s.offset, s.align))
        holes_->push_back(Where() + ": " + std::to_string(s.offset - end) + " bytes between " + before + " and " +
                          s.key + " belong to no key");
      end = std::max(end, s.offset + s.size);
      before = s.key;
    }
    if (size > end && !IsPadding(end, size, align))
      holes_->push_back(Where() + ": " + std::to_string(size - end) + " bytes after " + before + " belong to no key");
  }

 private:
  static std::size_t AlignUp(std::size_t v, std::size_t a) { return (v + a - 1) / a * a; }
  static bool IsPadding(std::size_t end, std::size_t next, std::size_t align) {
    return next == AlignUp(end, align) || (next - end < 8 && next % 8 == 0);
  }
  std::string Where() const { return path_.empty() ? "(top level)" : path_; }

  template <class T>
  void Nested(T* field, const std::string& key) {
    if constexpr (config::detail::HasSerialize<T>::value) {
      for (std::string& h : SchemaHoles(field, key)) holes_->push_back(std::move(h));
    } else if constexpr (config::detail::IsStdVector<T>::value || config::detail::IsOptional<T>::value) {
      using E = typename T::value_type;
      if constexpr (config::detail::HasSerialize<E>::value) {
        E element{};
        for (std::string& h : SchemaHoles(&element, key + "[]")) holes_->push_back(std::move(h));
      }
    }
  }

  const char* base_;
  std::string path_;
  std::vector<std::string>* holes_;
  std::vector<FieldSpan> spans_;
};

}  // namespace detail

template <class T>
std::vector<std::string> SchemaHoles(T* value, const std::string& path) {
  std::vector<std::string> holes;
  detail::LayoutArchive a(value, path, &holes);
  value->Serialize(&a);
  a.Finish(sizeof(T), alignof(T));
  return holes;
}

}  // namespace asaa::testing
