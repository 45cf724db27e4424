#pragma once
// Rectangular assignment (Hungarian method, shortest augmenting paths with
// potentials, O(n^2 m) for n <= m).

#include <limits>
#include <vector>

#include <Eigen/Core>

namespace asaa::core {

/// For each row, its column or -1. Entries that are >= infeasible (or NaN) may
/// not be used. The result has the largest number of feasible pairs, and among
/// those the least total cost (infeasible entries are padded with a constant
/// larger than any feasible total).
std::vector<int> SolveAssignment(const Eigen::MatrixXd& cost,
                                 double infeasible = std::numeric_limits<double>::infinity());

}  // namespace asaa::core
