#include "slam/track/log_sum.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "slam/track/dense_residuals.h"

namespace tessera::track {
namespace {

// Cauchy factors as the solver's pixel loops make them: mostly near 1, some outliers far out.
std::vector<double> factors(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> q(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::vector<double> f;
  for (int i = 0; i < n; ++i) {
    const double s = u(rng) < 0.05 ? 300.0 : 1.0;  // 5 % outliers at 300 sigma
    const double a = s * q(rng), b = q(rng);
    f.push_back((1 + a * a) * (1 + b * b));
  }
  return f;
}

// The product form must be the sum of the logarithms (relative 1e-12 over 200k factors, whose
// product overflows a double thousands of times over and so must fold), and no logarithm of
// nothing: an empty sum is exactly 0.
TEST(LogSum, IsTheSumOfTheLogarithmsAcrossManyFolds) {
  for (int n : {0, 1, 17, 200000}) {
    const std::vector<double> f = factors(n, 7u + static_cast<unsigned>(n));
    LogSum s;
    double want = 0;
    for (double x : f) {
      s.add(x);
      want += std::log(x);
    }
    if (n == 0) {
      EXPECT_EQ(s.value(), 0.0);
    } else {
      EXPECT_NEAR(s.value(), want, 1e-12 * want) << n;
    }
    EXPECT_TRUE(std::isfinite(s.value()));
  }
  LogSum s;
  s.add(1.0);
  EXPECT_EQ(s.value(), 0.0);
  s.reset();
  s.add(std::exp(2.0));
  EXPECT_NEAR(s.value(), 2.0, 1e-15);
}

// Stripes are summed separately and combined in order: the same value as one sum (to rounding),
// and the same bits whenever the same stripes are combined in the same order.
TEST(LogSum, StripesCombinedInOrderEqualOneSum) {
  const std::vector<double> f = factors(50000, 3u);
  LogSum one;
  for (double x : f) one.add(x);
  for (int stripes : {2, 16, 61}) {
    std::vector<LogSum> part(static_cast<size_t>(stripes));
    for (size_t i = 0; i < f.size(); ++i) part[i * stripes / f.size()].add(f[i]);
    LogSum a, b;
    for (const LogSum& p : part) a.add(p);
    for (const LogSum& p : part) b.add(p);
    EXPECT_NEAR(a.value(), one.value(), 1e-12 * one.value()) << stripes;
    EXPECT_EQ(a.value(), b.value());
  }
}

// cauchyFactor is the argument of cauchyPair's logarithm: c^2/2 log(factor) is the pair's cost,
// and a NaN residual contributes a factor of exactly 1.
TEST(CauchyFactor, TimesHalfTheSquaredScaleItsLogarithmIsTheCauchyPair) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (double c : {1e-3, 0.05, 0.5, 3.0}) {
    for (float r1 : {0.0f, 1e-6f, -0.02f, 0.3f, -2.5f, 40.0f}) {
      for (float r2 : {0.0f, 3e-7f, 0.01f, -1.0f, 7.0f, nan}) {
        const double want = cauchyPair(r1, r2, c);
        EXPECT_NEAR(0.5 * c * c * std::log(cauchyFactor(r1, r2, 1.0 / c)), want,
                    1e-14 * c * c + 1e-12 * want)
            << r1 << " " << r2;
      }
    }
    EXPECT_EQ(cauchyFactor(nan, nan, 1.0 / c), 1.0);
  }
}

}  // namespace
}  // namespace tessera::track
