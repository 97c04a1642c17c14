#include "slam/motion/statistic_calibration.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "slam/core/error.h"

namespace tessera::motion {
namespace {

constexpr double kNoLimit = std::numeric_limits<double>::infinity();
constexpr double kLimit = 23.4;  // mergeLimit of the default options

// chi2(6) draws times k (a model whose variances are k times too small), n per frame.
std::vector<double> draws(std::mt19937& rng, double k, int n) {
  std::chi_squared_distribution<double> chi2(6.0);
  std::vector<double> v(static_cast<std::size_t>(n));
  for (double& x : v) x = k * chi2(rng);
  return v;
}

TEST(ChiSquareQuantile, MatchesTablesAndTheTwoDofClosedForm) {
  // Reference values (R's qchisq to 7 digits).
  EXPECT_NEAR(chiSquareQuantileEvenDof(6, 0.1), 2.204131, 1e-6);
  EXPECT_NEAR(chiSquareQuantileEvenDof(6, 0.5), 5.348121, 1e-6);
  EXPECT_NEAR(chiSquareQuantileEvenDof(6, 0.95), 12.591587, 1e-6);
  EXPECT_NEAR(chiSquareQuantileEvenDof(4, 0.9), 7.779440, 1e-6);
  for (double q : {0.01, 0.1, 0.5, 0.99}) {
    EXPECT_NEAR(chiSquareQuantileEvenDof(2, q), -2.0 * std::log(1.0 - q), 1e-10) << q;
  }
  EXPECT_THROW(chiSquareQuantileEvenDof(3, 0.5), core::ParameterError);
  EXPECT_THROW(chiSquareQuantileEvenDof(0, 0.5), core::ParameterError);
  EXPECT_THROW(chiSquareQuantileEvenDof(6, 0.0), core::ParameterError);
  EXPECT_THROW(chiSquareQuantileEvenDof(6, 1.0), core::ParameterError);
  EXPECT_NEAR(chiSquareCdfEvenDof(6, 5.348121), 0.5, 1e-6);
  EXPECT_EQ(chiSquareCdfEvenDof(6, 0.0), 0.0);
  EXPECT_EQ(chiSquareCdfEvenDof(6, std::numeric_limits<double>::infinity()), 1.0);
  EXPECT_THROW(chiSquareCdfEvenDof(5, 1.0), core::ParameterError);
}

TEST(StatisticCalibration, RecoversTheVarianceErrorAndLeavesARightModelAlone) {
  std::mt19937 rng(3);
  for (double k : {1.0, 4.0}) {
    StatisticCalibration c(30, 0.1, 50, kNoLimit);
    for (int f = 0; f < 30; ++f) c.push({draws(rng, k, 40), draws(rng, 2.0 * k, 40), {}});
    const StatisticScales s = c.scales();
    EXPECT_GE(s.frame, 1.0);
    EXPECT_NEAR(s.frame, k, 0.12 * k) << k;
    EXPECT_NEAR(s.history, 2.0 * k, 0.24 * k) << k;
    EXPECT_EQ(s.baseline, 1.0);  // no values: as the model says
  }
  // A model too cautious (chi-square values half the size) is not tightened.
  StatisticCalibration c(30, 0.1, 50, kNoLimit);
  for (int f = 0; f < 30; ++f) c.push({draws(rng, 0.5, 40), {}, {}});
  EXPECT_EQ(c.scales().frame, 1.0);
}

// The loop segmentMultimotion closes: only the pairs that merge under the current scale
// (f / s < 23.4, b > 0.9) are pushed. Within-body pairs are k x chi2; the pairs across bodies
// (half of them) are large and, but for chance, never merge.
double closedLoopScale(double k, int frames, unsigned seed) {
  std::mt19937 rng(seed);
  StatisticCalibration c(30, 0.1, 50, kLimit);
  for (int f = 0; f < frames; ++f) {
    const double s = c.scales().frame;
    std::vector<double> all = draws(rng, k, 20);
    for (double x : draws(rng, 20.0, 20)) all.push_back(x + 30.0 * k);
    std::vector<double> merged;
    for (double x : all) {
      if (x / s < kLimit) merged.push_back(x);
    }
    c.push({merged, {}, {}});
  }
  return c.scales().frame;
}

TEST(StatisticCalibration, ModelsTheTruncationAtTheMergeTest) {
  // 4 x chi2 values of which only those below the merge limit (at scale 1) are seen: 56 % of
  // them, whose plain 10 % quantile would say 2.9.
  // One frame of many pairs, solved at scale 1 (so its limit is 23.4).
  std::mt19937 rng(9);
  StatisticCalibration c(30, 0.1, 50, kLimit);
  std::vector<double> seen;
  for (double x : draws(rng, 4.0, 3000)) {
    if (x < kLimit) seen.push_back(x);
  }
  std::vector<double> sorted = seen;
  std::sort(sorted.begin(), sorted.end());
  EXPECT_LT(sorted[sorted.size() / 10] / chiSquareQuantileEvenDof(6, 0.1), 3.2);  // plain
  c.push({seen, {}, {}});
  EXPECT_NEAR(c.scales().frame, 4.0, 0.3);
}

TEST(StatisticCalibration, FedWithTheMergedPairsItConvergesToTheVarianceErrorDespiteMovers) {
  for (unsigned seed = 1; seed <= 3; ++seed) {
    EXPECT_LT(closedLoopScale(1.0, 60, seed), 1.15) << seed;  // a right model stays as it is
    EXPECT_NEAR(closedLoopScale(4.0, 60, seed), 4.0, 0.5) << seed;
  }
  // Fed with every pair instead, half of them across bodies, the quantile is a within-body
  // value no longer: the scale overshoots (why only merged pairs are pushed).
  std::mt19937 rng(5);
  StatisticCalibration c(30, 0.1, 50, kNoLimit);
  for (int f = 0; f < 30; ++f) {
    std::vector<double> v = draws(rng, 1.0, 4);
    for (double x : draws(rng, 20.0, 36)) v.push_back(x + 30.0);
    c.push({v, {}, {}});
  }
  EXPECT_GT(c.scales().frame, 2.0);
}

TEST(StatisticCalibration, ForgetsOldFramesWaitsForSamplesAndCanBeOff) {
  std::mt19937 rng(7);
  StatisticCalibration c(10, 0.1, 50, kNoLimit);
  c.push({draws(rng, 4.0, 40), {}, {}});
  EXPECT_EQ(c.scales().frame, 1.0);  // 40 < 50 values
  c.push({draws(rng, 4.0, 40), {}, {}});
  EXPECT_GT(c.scales().frame, 2.5);
  for (int f = 0; f < 10; ++f) c.push({draws(rng, 1.0, 40), {}, {}});
  EXPECT_LT(c.scales().frame, 1.2);  // the 4x frames left the window
  // Non-finite and non-positive values (pairs without a statistic) are not counted.
  StatisticCalibration z(10, 0.1, 50, kNoLimit);
  z.push({std::vector<double>(100, 0.0), std::vector<double>(100, NAN), {}});
  EXPECT_EQ(z.scales().frame, 1.0);
  EXPECT_EQ(z.scales().history, 1.0);
  StatisticCalibration off(0, 0.1, 50, kNoLimit);
  for (int f = 0; f < 10; ++f) off.push({draws(rng, 4.0, 40), {}, {}});
  EXPECT_EQ(off.scales().frame, 1.0);
  EXPECT_THROW(StatisticCalibration(-1, 0.1, 50, kLimit), core::ParameterError);
  EXPECT_THROW(StatisticCalibration(10, 0.0, 50, kLimit), core::ParameterError);
  EXPECT_THROW(StatisticCalibration(10, 0.6, 50, kLimit), core::ParameterError);
  EXPECT_THROW(StatisticCalibration(10, 0.1, 0, kLimit), core::ParameterError);
  EXPECT_THROW(StatisticCalibration(10, 0.1, 50, 0.0), core::ParameterError);
  // From the options: their window, quantile, pool and merge limit (off with 0 frames).
  MultimotionOptions mo;
  mo.calibration_frames = 0;
  StatisticCalibration from_off(mo);
  from_off.push({draws(rng, 4.0, 100), {}, {}});
  EXPECT_EQ(from_off.scales().frame, 1.0);
  mo.calibration_frames = 30;
  mo.calibration_min_samples = 200;
  StatisticCalibration from(mo);
  from.push({draws(rng, 4.0, 100), {}, {}});
  EXPECT_EQ(from.scales().frame, 1.0);  // 100 < 200 values
  from.push({draws(rng, 4.0, 100), {}, {}});
  EXPECT_GT(from.scales().frame, 2.5);
}

}  // namespace
}  // namespace tessera::motion
