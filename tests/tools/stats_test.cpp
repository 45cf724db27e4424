// Bootstrap intervals against exact enumeration of the bootstrap distribution.

#include "tools/stats.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::tools {
namespace {

// every ordered resample of x (n^n of them), equally likely: the exact
// bootstrap distribution of the mean
std::vector<double> ExactBootstrapMeans(const std::vector<double>& x) {
  const std::size_t n = x.size();
  std::size_t total = 1;
  for (std::size_t i = 0; i < n; ++i) total *= n;
  std::vector<double> means;
  means.reserve(total);
  std::vector<std::size_t> idx(n, 0);
  for (std::size_t k = 0; k < total; ++k) {
    double s = 0.0;
    for (std::size_t i = 0; i < n; ++i) s += x[idx[i]];
    means.push_back(s / static_cast<double>(n));
    for (std::size_t i = 0; i < n && ++idx[i] == n; ++i) idx[i] = 0;
  }
  std::sort(means.begin(), means.end());
  return means;
}

TEST(BootstrapMean, ConstantSampleIsExact) {
  const Interval iv = BootstrapMean({2.5, 2.5, 2.5, 2.5});
  EXPECT_TRUE(iv.defined);
  EXPECT_EQ(iv.n, 4);
  EXPECT_EQ(iv.estimate, 2.5);
  EXPECT_EQ(iv.lo, 2.5);
  EXPECT_EQ(iv.hi, 2.5);
}

TEST(BootstrapMean, EmptyAndNonFinite) {
  EXPECT_FALSE(BootstrapMean({}).defined);
  const Interval iv = BootstrapMean({1.0, std::nan(""), 3.0, INFINITY});
  EXPECT_EQ(iv.n, 2);
  EXPECT_DOUBLE_EQ(iv.estimate, 2.0);
}

TEST(BootstrapMean, MatchesExactEnumeration) {
  const std::vector<double> x = {0.0, 1.0, 3.0, 7.0, 12.0};
  const std::vector<double> exact = ExactBootstrapMeans(x);
  BootstrapOptions o;
  o.resamples = 40000;
  o.seed = 7;
  const Interval iv = BootstrapMean(x, o);
  EXPECT_DOUBLE_EQ(iv.estimate, 23.0 / 5.0);
  EXPECT_NEAR(iv.lo, SortedQuantile(exact, 0.025), 0.2);
  EXPECT_NEAR(iv.hi, SortedQuantile(exact, 0.975), 0.2);
  EXPECT_LT(iv.lo, iv.estimate);
  EXPECT_GT(iv.hi, iv.estimate);
}

TEST(BootstrapMean, DeterministicForASeed) {
  const std::vector<double> x = {0, 0, 1, 2, 0, 5, 1, 0, 0, 3, 1, 0};
  const Interval a = BootstrapMean(x), b = BootstrapMean(x);
  EXPECT_EQ(a.lo, b.lo);
  EXPECT_EQ(a.hi, b.hi);
  BootstrapOptions other;
  other.seed = 99;
  const Interval c = BootstrapMean(x, other);
  EXPECT_NEAR(c.lo, a.lo, 0.3);
  EXPECT_NEAR(c.hi, a.hi, 0.3);
}

TEST(SortedQuantile, Type7Interpolation) {
  const std::vector<double> s = {1.0, 2.0, 4.0, 8.0};
  EXPECT_DOUBLE_EQ(SortedQuantile(s, 0.0), 1.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(s, 1.0), 8.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(s, 0.5), 3.0);
  EXPECT_DOUBLE_EQ(SortedQuantile(s, 1.0 / 3.0), 2.0);
}

TEST(PairedRelativeChange, ProportionalSampleIsExact) {
  const std::vector<double> b = {4, 2, 6, 8, 10, 2};
  std::vector<double> t;
  for (double v : b) t.push_back(0.25 * v);
  const Interval iv = PairedRelativeChange(t, b);
  ASSERT_TRUE(iv.defined);
  EXPECT_EQ(iv.n, 6);
  EXPECT_EQ(iv.estimate, -0.75);
  EXPECT_EQ(iv.lo, -0.75);
  EXPECT_EQ(iv.hi, -0.75);
}

TEST(PairedRelativeChange, ZeroReferenceIsUndefined) {
  const Interval iv = PairedRelativeChange({1, 2}, {0, 0});
  EXPECT_FALSE(iv.defined);
  EXPECT_EQ(iv.n, 2);
}

TEST(PairedRelativeChange, MatchesExactPairedEnumeration) {
  // pairs resampled together: enumerate all 6^6 index tuples
  const std::vector<double> t = {0, 1, 0, 2, 0, 1};
  const std::vector<double> b = {3, 2, 5, 4, 1, 6};
  const std::size_t n = t.size();
  std::vector<double> exact;
  std::vector<std::size_t> idx(n, 0);
  for (std::size_t k = 0; k < 46656; ++k) {
    double st = 0.0, sb = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      st += t[idx[i]];
      sb += b[idx[i]];
    }
    exact.push_back(st / sb - 1.0);  // b > 0: never zero
    for (std::size_t i = 0; i < n && ++idx[i] == n; ++i) idx[i] = 0;
  }
  std::sort(exact.begin(), exact.end());
  BootstrapOptions o;
  o.resamples = 40000;
  const Interval iv = PairedRelativeChange(t, b, o);
  EXPECT_DOUBLE_EQ(iv.estimate, 4.0 / 21.0 - 1.0);
  EXPECT_NEAR(iv.lo, SortedQuantile(exact, 0.025), 0.02);
  EXPECT_NEAR(iv.hi, SortedQuantile(exact, 0.975), 0.02);
}

}  // namespace
}  // namespace asaa::tools
