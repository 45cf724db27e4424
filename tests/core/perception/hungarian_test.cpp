#include "core/perception/hungarian.hpp"

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace asaa::core {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Score {
  int pairs = 0;
  double total = 0.0;
};

// brute force over all injective maps of the smaller side into the larger;
// infeasible pairs count as unassigned. Best: most pairs, then least cost.
void Enumerate(const Eigen::MatrixXd& c, bool rows_small, int k, std::vector<char>* used,
               int pairs, double total, Score* best) {
  const int n_small = static_cast<int>(rows_small ? c.rows() : c.cols());
  const int n_large = static_cast<int>(rows_small ? c.cols() : c.rows());
  if (k == n_small) {
    if (pairs > best->pairs || (pairs == best->pairs && total < best->total)) {
      best->pairs = pairs;
      best->total = total;
    }
    return;
  }
  for (int j = 0; j < n_large; ++j) {
    if ((*used)[static_cast<std::size_t>(j)]) continue;
    (*used)[static_cast<std::size_t>(j)] = 1;
    const double v = rows_small ? c(k, j) : c(j, k);
    if (std::isfinite(v))
      Enumerate(c, rows_small, k + 1, used, pairs + 1, total + v, best);
    else
      Enumerate(c, rows_small, k + 1, used, pairs, total, best);
    (*used)[static_cast<std::size_t>(j)] = 0;
  }
}

Score BruteForce(const Eigen::MatrixXd& c) {
  Score best;
  best.pairs = -1;
  best.total = kInf;
  const bool rows_small = c.rows() <= c.cols();
  std::vector<char> used(static_cast<std::size_t>(std::max(c.rows(), c.cols())), 0);
  Enumerate(c, rows_small, 0, &used, 0, 0.0, &best);
  return best;
}

TEST(Hungarian, MatchesBruteForceOnRandomMatrices) {
  std::mt19937_64 rng(42);
  std::uniform_int_distribution<int> size(1, 8);
  std::uniform_real_distribution<double> val(0.0, 10.0), unit(0.0, 1.0);
  for (int trial = 0; trial < 2000; ++trial) {
    const int n = size(rng);
    const int m = trial % 4 == 0 ? n : size(rng);  // a quarter square, the rest any shape
    const double p_inf = trial % 3 == 0 ? 0.0 : 0.5 * unit(rng);
    Eigen::MatrixXd c(n, m);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < m; ++j) c(i, j) = unit(rng) < p_inf ? kInf : val(rng);
    const std::vector<int> a = SolveAssignment(c);
    ASSERT_EQ(a.size(), static_cast<std::size_t>(n));
    // a valid assignment on feasible entries only, each column at most once
    std::vector<int> col_use(static_cast<std::size_t>(m), 0);
    Score got;
    for (int i = 0; i < n; ++i) {
      const int j = a[static_cast<std::size_t>(i)];
      if (j < 0) continue;
      ASSERT_LT(j, m);
      ASSERT_TRUE(std::isfinite(c(i, j))) << "trial " << trial;
      ASSERT_EQ(++col_use[static_cast<std::size_t>(j)], 1) << "trial " << trial;
      got.pairs += 1;
      got.total += c(i, j);
    }
    const Score want = BruteForce(c);
    ASSERT_EQ(got.pairs, want.pairs) << "trial " << trial << " (" << n << "x" << m << ")";
    ASSERT_NEAR(got.total, want.total, 1e-9) << "trial " << trial << " (" << n << "x" << m << ")";
  }
}

TEST(Hungarian, PrefersMorePairsOverLowerCost) {
  // row 0 could take column 0 cheaply, but then row 1 gets nothing
  Eigen::MatrixXd c(2, 2);
  c << 1.0, 100.0, 1.0, kInf;
  const std::vector<int> a = SolveAssignment(c);
  EXPECT_EQ(a[0], 1);
  EXPECT_EQ(a[1], 0);
}

TEST(Hungarian, ThresholdMarksInfeasible) {
  Eigen::MatrixXd c(2, 3);
  c << 5.0, 20.0, 30.0, 40.0, 2.0, 50.0;
  const std::vector<int> a = SolveAssignment(c, 10.0);
  EXPECT_EQ(a[0], 0);
  EXPECT_EQ(a[1], 1);
  Eigen::MatrixXd d(1, 2);
  d << 11.0, 12.0;
  EXPECT_EQ(SolveAssignment(d, 10.0)[0], -1);
}

TEST(Hungarian, EmptyAndNaN) {
  EXPECT_TRUE(SolveAssignment(Eigen::MatrixXd(0, 3)).empty());
  const std::vector<int> a = SolveAssignment(Eigen::MatrixXd(2, 0));
  EXPECT_EQ(a, std::vector<int>({-1, -1}));
  Eigen::MatrixXd c(1, 2);
  c << std::numeric_limits<double>::quiet_NaN(), 3.0;
  EXPECT_EQ(SolveAssignment(c)[0], 1);
}

}  // namespace
}  // namespace asaa::core
