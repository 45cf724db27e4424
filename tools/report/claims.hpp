#pragma once
// The paper's claims of Sec. V-A ("Simulation Tests") and the rule that
// gives each a verdict from a sweep (results/README.md "The paper's claims
// beside ours"): reproduced, not reproduced, opposite, or not enough runs
// to tell.

#include <string>
#include <vector>

#include "tools/experiment/stats.hpp"
#include "tools/experiment/summary.hpp"

namespace asaa::tools {

/// One claim of Sec. V-A, in the terms of our metrics.
struct PaperClaim {
  enum class Kind {
    kChange,   // a paired relative change of `metric`, treatment against reference
    kNone,     // no event of `metric` in the runs of `paradigms`
    kSeveral,  // several (>= 2) events of `metric` in each scenario of `scenarios`
  };
  std::string id;                      // stable name, e.g. "street_asaa_moving"
  std::string text;                    // the claim in words
  Kind kind = Kind::kChange;
  std::vector<std::string> scenarios;  // task types ("street", "arena") the claim is about
  std::string metric;                  // summary.csv column
  // kChange: (treatment, reference) paradigm pairs, pooled over their seeds
  std::vector<std::pair<std::string, std::string>> pairs;
  double paper_change = 0.0;  // kChange: the paper's figure (-0.83 is -83%); NaN: a direction only
  int direction = -1;         // kChange: -1 lower, +1 higher
  std::vector<std::string> paradigms;  // kNone, kSeveral
  std::string paper;                   // the paper's figure as the paper puts it
};

/// The claims, in the paper's order.
const std::vector<PaperClaim>& PaperClaims();

/// Fewer paired seeds (kChange; distinct seeds when pairs are pooled) or
/// runs in a scenario (kNone, kSeveral) than this: "not enough runs to tell".
inline constexpr int kClaimMinRuns = 10;
/// A change is "reproduced" or "opposite" only when the paired sign-flip
/// test rejects "no difference" at this level (two-sided).
inline constexpr double kClaimAlpha = 0.05;

/// A claim beside our result.
struct ClaimResult {
  const PaperClaim* claim = nullptr;
  std::string ours;     // our figure with its 95% interval and n, in words
  std::string verdict;  // "reproduced", "not reproduced", "opposite", "not enough runs to tell"
  std::string why;      // the verdict's reason in words
  Interval change;      // kChange: our paired change
  SignFlip test;        // kChange: the paired sign-flip test of the same pairs
};

/// The verdict of a paired change [lo, hi] over n pairs with sign-flip p
/// against the paper's figure c (NaN: direction only) in `direction`; the
/// rule of results/README.md.
std::string ChangeVerdict(const Interval& change, double p, double paper_change, int direction, std::string* why);

/// The variants of these rows in first-appearance order.
std::vector<std::string> ClaimVariants(const std::vector<SummaryRow>& rows);

/// Every claim against the rows of a sweep: the runs that did not fail, of
/// `variant` (empty: "base" when present, else the first variant), by task type.
std::vector<ClaimResult> EvaluateClaims(const std::vector<SummaryRow>& rows, const BootstrapOptions& options,
                                        const std::string& variant = "");

}  // namespace asaa::tools
