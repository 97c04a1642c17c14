#include "eval/hungarian.h"

#include <limits>

#include "slam/core/error.h"

namespace tessera::eval {

namespace {

// Shortest augmenting paths with row/column potentials (the O(n^2 m) form of Kuhn-Munkres).
// Requires rows <= cols. Index 0 of the column arrays is a virtual column that holds the row
// being inserted; real rows and columns are 1-based inside this function.
std::vector<int> assignRowsToColumns(const Eigen::MatrixXd& a) {
  const int n = static_cast<int>(a.rows());
  const int m = static_cast<int>(a.cols());
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> row_pot(n + 1, 0.0), col_pot(m + 1, 0.0);
  std::vector<int> owner(m + 1, 0);  // row (1-based) that holds column j, 0 = free
  std::vector<int> prev(m + 1, 0);   // previous column on the alternating path
  for (int row = 1; row <= n; ++row) {
    owner[0] = row;
    int col = 0;
    std::vector<double> slack(m + 1, inf);
    std::vector<char> visited(m + 1, 0);
    // Grow a tree of tight edges from `row` until it reaches a free column (Dijkstra on reduced
    // costs, which stay non-negative thanks to the potentials).
    do {
      visited[col] = 1;
      const int r = owner[col];
      double delta = inf;
      int next = 0;
      for (int j = 1; j <= m; ++j) {
        if (visited[j]) continue;
        const double reduced = a(r - 1, j - 1) - row_pot[r] - col_pot[j];
        if (reduced < slack[j]) {
          slack[j] = reduced;
          prev[j] = col;
        }
        if (slack[j] < delta) {
          delta = slack[j];
          next = j;
        }
      }
      for (int j = 0; j <= m; ++j) {
        if (visited[j]) {
          row_pot[owner[j]] += delta;
          col_pot[j] -= delta;
        } else {
          slack[j] -= delta;
        }
      }
      col = next;
    } while (owner[col] != 0);
    // Flip the alternating path back to the virtual column.
    while (col != 0) {
      const int p = prev[col];
      owner[col] = owner[p];
      col = p;
    }
  }
  std::vector<int> row_to_col(n, -1);
  for (int j = 1; j <= m; ++j) {
    if (owner[j] != 0) row_to_col[owner[j] - 1] = j - 1;
  }
  return row_to_col;
}

}  // namespace

Assignment minCostAssignment(const Eigen::MatrixXd& cost) {
  if (!cost.allFinite()) {
    throw core::ParameterError("minCostAssignment: the cost matrix has a non-finite entry");
  }
  Assignment result;
  result.row_to_col.assign(cost.rows(), -1);
  result.col_to_row.assign(cost.cols(), -1);
  if (cost.rows() == 0 || cost.cols() == 0) return result;
  const bool transpose = cost.rows() > cost.cols();
  const std::vector<int> match =
      transpose ? assignRowsToColumns(cost.transpose()) : assignRowsToColumns(cost);
  for (int k = 0; k < static_cast<int>(match.size()); ++k) {
    if (match[k] < 0) continue;
    const int row = transpose ? match[k] : k;
    const int col = transpose ? k : match[k];
    result.row_to_col[row] = col;
    result.col_to_row[col] = row;
  }
  // Summed in row order so the total is reproducible bit for bit.
  for (int r = 0; r < static_cast<int>(cost.rows()); ++r) {
    if (result.row_to_col[r] >= 0) result.total += cost(r, result.row_to_col[r]);
  }
  return result;
}

Assignment maxWeightAssignment(const Eigen::MatrixXd& weight) {
  if (!weight.allFinite()) {
    throw core::ParameterError("maxWeightAssignment: the weight matrix has a non-finite entry");
  }
  Assignment result = minCostAssignment(-weight);
  result.total = -result.total;
  return result;
}

}  // namespace tessera::eval
