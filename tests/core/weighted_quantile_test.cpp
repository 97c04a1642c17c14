#include "slam/core/weighted_quantile.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::core {
namespace {

// The quantile counts weight, not samples; NaN values and empty weights do not count; the
// input order does not matter; none left is nullopt.
TEST(WeightedQuantile, CountsWeightNotSamples) {
  EXPECT_FALSE(weightedQuantile({}, 0.5).has_value());
  EXPECT_FALSE(weightedQuantile({{std::nan(""), 3.0}, {1.0, 0.0}}, 0.5).has_value());
  const std::vector<std::pair<double, double>> s = {{0.3, 300.0}, {0.1, 100.0}, {0.2, 100.0}};
  EXPECT_EQ(weightedQuantile(s, 0.0), 0.1);
  EXPECT_EQ(weightedQuantile(s, 0.2), 0.1);  // 100 of 500 at or below 0.1
  EXPECT_EQ(weightedQuantile(s, 0.3), 0.2);
  EXPECT_EQ(weightedQuantile(s, 0.5), 0.3);  // the heavy sample decides, not the sample count
  EXPECT_EQ(weightedQuantile(s, 1.0), 0.3);
  EXPECT_EQ(weightedQuantile({{-2.0, 1.0}, {5.0, 1.0}}, 0.5), -2.0);  // reaches exactly half
  std::vector<std::pair<double, double>> with_bad = s;
  with_bad.push_back({std::nan(""), 1000.0});
  with_bad.push_back({5.0, 0.0});
  with_bad.push_back({-1.0, -4.0});
  EXPECT_EQ(weightedQuantile(with_bad, 0.5), 0.3);
  EXPECT_EQ(weightedQuantile(with_bad, 0.0), 0.1);
  const std::vector<std::pair<double, double>> reversed(s.rbegin(), s.rend());
  EXPECT_EQ(weightedQuantile(reversed, 0.3), 0.2);
}

}  // namespace
}  // namespace tessera::core
