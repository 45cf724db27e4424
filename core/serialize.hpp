#pragma once
// The vocabulary of parameter structs (Drake's Serialize pattern).
//
// Every parameter struct has one member template that visits each field:
//
//   struct SudParams {
//     double eps1 = 1.0;  // weight of horizontal displacement (-)
//     template <typename Archive>
//     void Serialize(Archive* a) {
//       a->Visit("eps1", &eps1, Check().AtLeast(0.0));
//     }
//   };
//
// The YAML loader, the dumper and `--set` are archives (outside core/); core/
// only states names, defaults and constraints, so it stays free of I/O.
//
// A choice is an enum class with the names of its values, in order, in a
// function beside it (found by argument-dependent lookup):
//
//   enum class RayWalk { kDda, kBresenham };
//   constexpr std::array<const char*, 2> EnumNames(RayWalk) { return {"dda", "bresenham"}; }
//
// The archives read and write the names; any other is refused with
// "expected one of 'dda', 'bresenham', got ...".

#include <array>
#include <cstddef>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace asaa {

/// Every number of a configuration lies in [-kMaxMagnitude, kMaxMagnitude]
/// unless its Check states a bound of its own: 1000 km, 11 days, any gain.
inline constexpr double kMaxMagnitude = 1e6;

/// True for an enum E with EnumNames(E) (see the file comment).
template <class E, class = void>
struct IsNamedEnum : std::false_type {};
template <class E>
struct IsNamedEnum<E, std::void_t<decltype(EnumNames(E{}))>> : std::is_enum<E> {};

/// The name of a choice's value.
template <class E, std::enable_if_t<IsNamedEnum<E>::value, int> = 0>
[[nodiscard]] const char* NameOf(E v) {
  return EnumNames(E{})[static_cast<std::size_t>(v)];
}

/// The names of a choice's values, in order.
template <class E>
[[nodiscard]] std::vector<std::string> NamesOf() {
  const auto names = EnumNames(E{});
  return std::vector<std::string>(names.begin(), names.end());
}

/// Constraint on one field: numeric bounds, allowed strings, required.
struct Check {
  double lo = -kMaxMagnitude;
  double hi = kMaxMagnitude;
  bool lo_open = false;  // true: lo itself is not allowed
  bool hi_open = false;  // true: hi itself is not allowed
  bool required = false;  // key must be present in the file
  std::vector<std::string> one_of;  // allowed values of a string field

  Check& AtLeast(double v) { lo = v; lo_open = false; return *this; }
  Check& Above(double v) { lo = v; lo_open = true; return *this; }
  Check& AtMost(double v) { hi = v; hi_open = false; return *this; }
  Check& Below(double v) { hi = v; hi_open = true; return *this; }
  Check& In(double a, double b) { lo = a; hi = b; lo_open = hi_open = false; return *this; }
  Check& Positive() { return Above(0.0); }
  Check& NonNegative() { return AtLeast(0.0); }
  Check& Required() { required = true; return *this; }
  Check& OneOf(std::vector<std::string> values) { one_of = std::move(values); return *this; }

  /// True when v satisfies the numeric bounds.
  [[nodiscard]] bool Admits(double v) const {
    if (!(v == v)) return false;  // NaN never admitted
    if (lo_open ? !(v > lo) : !(v >= lo)) return false;
    if (hi_open ? !(v < hi) : !(v <= hi)) return false;
    return true;
  }
  /// Human text for the bounds, e.g. "a number in (0, 5]".
  [[nodiscard]] std::string Describe(const std::string& what) const {
    auto num = [](double v) {
      if (v == kMaxMagnitude || v == -kMaxMagnitude) return std::string(v < 0 ? "-1e6" : "1e6");
      std::string s = std::to_string(v);
      // trim trailing zeros of std::to_string
      if (s.find('.') != std::string::npos) {
        while (!s.empty() && s.back() == '0') s.pop_back();
        if (!s.empty() && s.back() == '.') s.pop_back();
      }
      return s;
    };
    const bool has_lo = lo != -std::numeric_limits<double>::infinity();
    const bool has_hi = hi != std::numeric_limits<double>::infinity();
    if (has_lo && has_hi)
      return what + " in " + (lo_open ? "(" : "[") + num(lo) + ", " + num(hi) + (hi_open ? ")" : "]");
    if (has_lo) return what + (lo_open ? " > " : " >= ") + num(lo);
    return what + (hi_open ? " < " : " <= ") + num(hi);
  }
};

}  // namespace asaa
