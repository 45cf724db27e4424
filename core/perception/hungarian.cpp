#include "core/perception/hungarian.hpp"

#include <algorithm>
#include <cmath>

namespace asaa::core {

namespace {

// square-or-wide (n <= m) dense assignment minimising the total; every row gets
// a column. a is (n x m). Returns column per row.
std::vector<int> SolveWide(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double kInf = std::numeric_limits<double>::infinity();
  // 1-based potentials u (rows), v (columns); p[j]: row matched to column j
  std::vector<double> u(static_cast<std::size_t>(n + 1), 0.0), v(static_cast<std::size_t>(m + 1), 0.0);
  std::vector<int> p(static_cast<std::size_t>(m + 1), 0), way(static_cast<std::size_t>(m + 1), 0);
  std::vector<double> minv(static_cast<std::size_t>(m + 1));
  std::vector<char> used(static_cast<std::size_t>(m + 1));
  for (int i = 1; i <= n; ++i) {
    // grow a shortest augmenting path from row i
    p[0] = i;
    int j0 = 0;
    std::fill(minv.begin(), minv.end(), kInf);
    std::fill(used.begin(), used.end(), 0);
    do {
      used[static_cast<std::size_t>(j0)] = 1;
      const int i0 = p[static_cast<std::size_t>(j0)];
      double delta = kInf;
      int j1 = 0;
      for (int j = 1; j <= m; ++j) {
        const auto js = static_cast<std::size_t>(j);
        if (used[js]) continue;
        const double cur = a(i0 - 1, j - 1) - u[static_cast<std::size_t>(i0)] - v[js];
        if (cur < minv[js]) {
          minv[js] = cur;
          way[js] = j0;
        }
        if (minv[js] < delta) {
          delta = minv[js];
          j1 = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        const auto js = static_cast<std::size_t>(j);
        if (used[js]) {
          u[static_cast<std::size_t>(p[js])] += delta;
          v[js] -= delta;
        } else {
          minv[js] -= delta;
        }
      }
      j0 = j1;
    } while (p[static_cast<std::size_t>(j0)] != 0);
    // flip the path
    do {
      const int j1 = way[static_cast<std::size_t>(j0)];
      p[static_cast<std::size_t>(j0)] = p[static_cast<std::size_t>(j1)];
      j0 = j1;
    } while (j0 != 0);
  }
  std::vector<int> col(static_cast<std::size_t>(n), -1);
  for (int j = 1; j <= m; ++j)
    if (p[static_cast<std::size_t>(j)] != 0) col[static_cast<std::size_t>(p[static_cast<std::size_t>(j)] - 1)] = j - 1;
  return col;
}

}  // namespace

std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost, double infeasible) {
  const Eigen::Index n = cost.rows();
  const Eigen::Index m = cost.cols();
  std::vector<int> result(static_cast<std::size_t>(n), -1);
  if (n == 0 || m == 0) return result;

  auto feasible = [&](double c) { return std::isfinite(c) && c < infeasible; };
  // pad infeasible entries with a constant larger than any difference of
  // feasible totals: then more feasible pairs always win, ties by cost
  double max_abs = 0.0;
  bool any = false;
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j)
      if (feasible(cost(i, j))) {
        max_abs = std::max(max_abs, std::abs(cost(i, j)));
        any = true;
      }
  if (!any) return result;
  const double r = static_cast<double>(std::min(n, m));
  const double big = (2.0 * r + 1.0) * (max_abs + 1.0);
  const bool transpose = n > m;
  Eigen::MatrixXd a(transpose ? m : n, transpose ? n : m);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < m; ++j) {
      const double c = feasible(cost(i, j)) ? cost(i, j) : big;
      if (transpose) a(j, i) = c; else a(i, j) = c;
    }
  const std::vector<int> col = SolveWide(a);
  for (std::size_t k = 0; k < col.size(); ++k) {
    const int i = transpose ? col[k] : static_cast<int>(k);
    const int j = transpose ? static_cast<int>(k) : col[k];
    if (i < 0 || j < 0) continue;
    if (feasible(cost(i, j))) result[static_cast<std::size_t>(i)] = j;
  }
  return result;
}

}  // namespace asaa::core
