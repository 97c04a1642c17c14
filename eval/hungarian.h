#pragma once
// Optimal assignment on rectangular matrices (Kuhn-Munkres with potentials, O(n^2 m)).
#include <Eigen/Core>
#include <vector>

namespace tessera::eval {

/// A one-to-one assignment between the rows and the columns of a matrix.
struct Assignment {
  std::vector<int> row_to_col;  ///< column of each row, -1 when the row is left unassigned
  std::vector<int> col_to_row;  ///< row of each column, -1 when the column is left unassigned
  double total = 0.0;           ///< sum of the matrix entries of the assigned pairs
};

/// Assigns min(rows, cols) pairs, each row and column at most once, minimising the total cost.
/// An empty matrix gives an empty assignment. Ties between optimal assignments are broken
/// deterministically (the same matrix always gives the same answer). Throws
/// core::ParameterError when an entry is not finite.
Assignment minCostAssignment(const Eigen::MatrixXd& cost);

/// Same, maximising the total weight (for example total IoU).
Assignment maxWeightAssignment(const Eigen::MatrixXd& weight);

}  // namespace tessera::eval
