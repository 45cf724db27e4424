#pragma once
// Statistics of a sweep (and of `bench --against`): percentile bootstrap
// confidence intervals of a mean and of the paired relative change between
// two paradigms (or builds) on the same seeds.
// Seeded and deterministic (std::mt19937_64, indices by modulo-free
// rejection, so the same seed gives the same interval on every platform).

#include <cstdint>
#include <vector>

namespace asaa::tools {

struct BootstrapOptions {
  int resamples = 4000;      // bootstrap resamples (-)
  double level = 0.95;       // confidence level (-)
  std::uint64_t seed = 1;    // of the resampling
};

/// A point estimate with its percentile interval.
struct Interval {
  double estimate = 0.0;
  double lo = 0.0;
  double hi = 0.0;
  int n = 0;             // sample size (pairs for a paired change)
  bool defined = false;  // false: empty sample, or a zero baseline total
};

/// Linear-interpolated quantile (type 7) of a sorted sample, q in [0, 1].
double SortedQuantile(const std::vector<double>& sorted, double q);

/// The mean of x and its percentile bootstrap interval (resampling x with
/// replacement). Non-finite values are left out.
Interval BootstrapMean(const std::vector<double>& x, const BootstrapOptions& options = {});

/// The paired relative change of `treatment` against `baseline` on the same
/// seeds (element i of both from seed i): sum(t) / sum(b) - 1 (-0.83 is
/// "-83%"), with the interval of a paired bootstrap over seeds (pairs
/// resampled together; resamples with a zero baseline sum are redrawn).
/// Undefined when the baseline sums to zero. Pairs with a non-finite member
/// are left out.
Interval PairedRelativeChange(const std::vector<double>& treatment, const std::vector<double>& baseline,
                              const BootstrapOptions& options = {});

/// The paired sign-flip (permutation) test of "no difference" between
/// treatment and baseline on the same seeds: under it each pair's difference
/// d_i = t_i - b_i is as likely to have either sign, and p is the share of
/// the 2^n sign assignments whose |sum d| reaches the observed one
/// (two-sided). The statistic orders the resamples as sum(t) / sum(b) - 1
/// does, since sum(t) + sum(b) is the same in all of them. Exact: by
/// counting the sums when every d_i is an integer (event counts; sum |d_i|
/// up to 10^6), by enumeration when n <= 20; otherwise a Monte Carlo
/// estimate from `draws` seeded assignments, (k + 1) / (draws + 1).
/// Pairs with a non-finite member are left out; n = 0 gives p = 1.
struct SignFlip {
  double p = 1.0;
  int n = 0;           // pairs used
  bool exact = true;   // false: the Monte Carlo estimate
};
SignFlip SignFlipTest(const std::vector<double>& treatment, const std::vector<double>& baseline,
                      std::uint64_t seed = 1, int draws = 200000);

}  // namespace asaa::tools
