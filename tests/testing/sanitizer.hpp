#pragma once
// Test sizes in the sanitizer pass (tools/test --sanitize). There a test's job
// is memory errors and undefined behaviour, which a few trials find as well as
// many; the statistics at full size run in the normal pass. A test sized by
// Trials() asserts the same property in both, with counts scaled to match.

namespace asaa::testing {

#if defined(__SANITIZE_ADDRESS__)
inline constexpr bool kSanitized = true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
inline constexpr bool kSanitized = true;
#else
inline constexpr bool kSanitized = false;
#endif
#else
inline constexpr bool kSanitized = false;
#endif

/// n in the normal build; n / divisor (at least 1) under AddressSanitizer.
constexpr int Trials(int n, int divisor = 4) {
  return kSanitized ? (n / divisor > 0 ? n / divisor : 1) : n;
}

}  // namespace asaa::testing
