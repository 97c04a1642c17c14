#pragma once
// The shared expectation of the motion tests' pair statistics: draws of a chi-square with 6 dof
// (two planes that move together, the model's noise), judged by their mean and by how many
// exceed 23.4, where b falls below 0.9 at the default lambda_2 and tau.
#include <gtest/gtest.h>

#include <vector>

namespace tessera::testing {

inline void expectChiSquare6(const std::vector<double>& d2) {
  ASSERT_FALSE(d2.empty());
  double sum = 0.0;
  int above = 0;
  for (double x : d2) {
    sum += x;
    above += x > 23.4;
  }
  // chi-square with 6 dof: mean 6, P(> 23.4) = 7e-4.
  const double mean = sum / static_cast<double>(d2.size());
  EXPECT_GT(mean, 4.0);
  EXPECT_LT(mean, 8.5);
  EXPECT_LE(above, 1);
}

}  // namespace tessera::testing
