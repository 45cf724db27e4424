// Bootstrap intervals against exact enumeration of the bootstrap distribution.

#include "tools/experiment/stats.hpp"

#include <algorithm>
#include <cmath>
#include <random>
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

// the sign-flip test against hand counts and a brute-force enumeration
TEST(SignFlipTest, HandCountedSmallCases) {
  // d = (1, 2, 3): sums of +-1 +-2 +-3 are -6 -4 -2 0 0 2 4 6; |sum| >= 6 in 2 of 8
  SignFlip r = SignFlipTest({2, 3, 4}, {1, 1, 1});
  EXPECT_TRUE(r.exact);
  EXPECT_EQ(r.n, 3);
  EXPECT_DOUBLE_EQ(r.p, 0.25);
  // observed |sum| = 2 (d = 1, -2, 3 -> 2): |sum| >= 2 in 6 of 8
  EXPECT_DOUBLE_EQ(SignFlipTest({2, 0, 4}, {1, 2, 1}).p, 0.75);
  // zero differences change nothing; all zero gives 1
  EXPECT_DOUBLE_EQ(SignFlipTest({2, 3, 4, 5}, {1, 1, 1, 5}).p, 0.25);
  EXPECT_DOUBLE_EQ(SignFlipTest({1, 1}, {1, 1}).p, 1.0);
  EXPECT_DOUBLE_EQ(SignFlipTest({}, {}).p, 1.0);
  // non-finite pairs are left out
  EXPECT_EQ(SignFlipTest({2, NAN, 4}, {1, 1, INFINITY}).n, 1);
}

TEST(SignFlipTest, CountingAndEnumerationAgreeWithBruteForce) {
  std::mt19937_64 rng(7);
  std::uniform_int_distribution<int> count(0, 6);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 14;
    std::vector<double> t, b;
    for (int i = 0; i < n; ++i) {
      t.push_back(count(rng));
      b.push_back(count(rng));
    }
    // brute force over the 2^n assignments
    double obs = 0.0;
    for (int i = 0; i < n; ++i) obs += t[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)];
    long hits = 0;
    for (long m = 0; m < (1L << n); ++m) {
      double s = 0.0;
      for (int i = 0; i < n; ++i) s += ((m >> i) & 1 ? -1.0 : 1.0) * (t[static_cast<std::size_t>(i)] - b[static_cast<std::size_t>(i)]);
      if (std::abs(s) >= std::abs(obs) - 1e-9) ++hits;
    }
    const double want = static_cast<double>(hits) / static_cast<double>(1L << n);
    EXPECT_NEAR(SignFlipTest(t, b).p, want, 1e-12) << "trial " << trial;  // integers: counting
    std::vector<double> ts = t, bs = b;  // the same differences, not integers: enumeration
    for (auto& x : ts) x *= 0.1;
    for (auto& x : bs) x *= 0.1;
    EXPECT_NEAR(SignFlipTest(ts, bs).p, want, 1e-12) << "trial " << trial;
  }
}

TEST(SignFlipTest, MonteCarloIsSeededAndNearTheExactValue) {
  // 30 pairs of speeds (not integers, more than 20): Monte Carlo
  std::vector<double> t, b;
  std::vector<double> ti, bi;  // the same differences x 10 as integers: exact
  for (int i = 0; i < 30; ++i) {
    const int d = (i % 3) - (i % 7 == 0 ? 2 : 0);
    t.push_back(1.0 + 0.1 * d);
    b.push_back(1.0);
    ti.push_back(d);
    bi.push_back(0.0);
  }
  const SignFlip mc = SignFlipTest(t, b, 3);
  EXPECT_FALSE(mc.exact);
  EXPECT_EQ(mc.p, SignFlipTest(t, b, 3).p);
  const SignFlip exact = SignFlipTest(ti, bi);
  EXPECT_TRUE(exact.exact);
  EXPECT_NEAR(mc.p, exact.p, 0.005);  // 200000 draws: standard error below 0.0012
}

}  // namespace
}  // namespace asaa::tools
