// Kuhn-Munkres against exhaustive search, plus the contract on edge cases.
#include "eval/hungarian.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>

#include "slam/core/error.h"

namespace tessera::eval {
namespace {

// Minimum total cost over all one-to-one assignments of min(rows, cols) pairs.
double bruteForceMinCost(const Eigen::MatrixXd& c) {
  const bool transpose = c.rows() > c.cols();
  const Eigen::MatrixXd a = transpose ? Eigen::MatrixXd(c.transpose()) : c;
  std::vector<int> cols(a.cols());
  std::iota(cols.begin(), cols.end(), 0);
  double best = std::numeric_limits<double>::infinity();
  do {
    double total = 0.0;
    for (int r = 0; r < a.rows(); ++r) total += a(r, cols[r]);
    best = std::min(best, total);
  } while (std::next_permutation(cols.begin(), cols.end()));
  return best;
}

void expectConsistent(const Assignment& a, const Eigen::MatrixXd& c) {
  ASSERT_EQ(a.row_to_col.size(), static_cast<std::size_t>(c.rows()));
  ASSERT_EQ(a.col_to_row.size(), static_cast<std::size_t>(c.cols()));
  int assigned = 0;
  double total = 0.0;
  for (int r = 0; r < c.rows(); ++r) {
    const int col = a.row_to_col[r];
    if (col < 0) continue;
    ++assigned;
    EXPECT_EQ(a.col_to_row[col], r);
    total += c(r, col);
  }
  for (int col = 0; col < c.cols(); ++col) {
    if (a.col_to_row[col] >= 0) {
      EXPECT_EQ(a.row_to_col[a.col_to_row[col]], col);
    }
  }
  EXPECT_EQ(assigned, std::min(c.rows(), c.cols()));
  EXPECT_DOUBLE_EQ(a.total, total);
}

TEST(Hungarian, HandExample) {
  Eigen::MatrixXd c(3, 3);
  c << 4, 1, 3,  //
      2, 0, 5,   //
      3, 2, 2;
  const Assignment a = minCostAssignment(c);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{1, 0, 2}));
  EXPECT_EQ(a.total, 5.0);
}

TEST(Hungarian, MatchesBruteForceOnRandomRectangularMatrices) {
  std::mt19937 rng(20240611);
  for (int trial = 0; trial < 400; ++trial) {
    const int rows = 1 + static_cast<int>(rng() % 6);
    const int cols = 1 + static_cast<int>(rng() % 6);
    Eigen::MatrixXd c(rows, cols);
    // Half the trials on a few integers (many ties), half on continuous values.
    for (int r = 0; r < rows; ++r) {
      for (int k = 0; k < cols; ++k) {
        c(r, k) = trial % 2 ? static_cast<double>(rng() % 4)
                            : static_cast<double>(rng()) / 4294967296.0 - 0.3;
      }
    }
    SCOPED_TRACE("trial " + std::to_string(trial));
    const Assignment a = minCostAssignment(c);
    expectConsistent(a, c);
    EXPECT_NEAR(a.total, bruteForceMinCost(c), 1e-12);
    const Assignment w = maxWeightAssignment(c);
    expectConsistent(w, c);
    EXPECT_NEAR(w.total, -bruteForceMinCost(-c), 1e-12);
  }
}

TEST(Hungarian, SameMatrixSameAnswer) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Ones(4, 5);  // every assignment is optimal
  const Assignment a = minCostAssignment(c);
  const Assignment b = minCostAssignment(c);
  EXPECT_EQ(a.row_to_col, b.row_to_col);
  expectConsistent(a, c);
}

TEST(Hungarian, EmptyMatrices) {
  const Assignment a = minCostAssignment(Eigen::MatrixXd(0, 3));
  EXPECT_TRUE(a.row_to_col.empty());
  EXPECT_EQ(a.col_to_row, (std::vector<int>{-1, -1, -1}));
  EXPECT_EQ(a.total, 0.0);
  const Assignment b = maxWeightAssignment(Eigen::MatrixXd(2, 0));
  EXPECT_EQ(b.row_to_col, (std::vector<int>{-1, -1}));
}

TEST(Hungarian, TallMatrixLeavesRowsUnassigned) {
  Eigen::MatrixXd w(3, 1);
  w << 0.2, 0.9, 0.5;
  const Assignment a = maxWeightAssignment(w);
  EXPECT_EQ(a.row_to_col, (std::vector<int>{-1, 0, -1}));
  EXPECT_EQ(a.col_to_row, (std::vector<int>{1}));
  EXPECT_EQ(a.total, 0.9);
}

TEST(Hungarian, NonFiniteEntryIsAParameterError) {
  Eigen::MatrixXd c = Eigen::MatrixXd::Zero(2, 2);
  c(1, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(minCostAssignment(c), core::ParameterError);
  c(1, 0) = std::numeric_limits<double>::infinity();
  EXPECT_THROW(maxWeightAssignment(c), core::ParameterError);
}

}  // namespace
}  // namespace tessera::eval
