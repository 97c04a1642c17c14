// The sensor model's random numbers: the ziggurat normal against the ideal N(0, 1) (moments,
// tail probabilities, a binned chi-square), the rounded-normal table against its exact
// probabilities, and the independence of SplitMix64 streams.
#include "datasets/synth/fast_random.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

namespace tessera::synth {
namespace {

double normalTail(double x) { return 0.5 * std::erfc(x / std::sqrt(2.0)); }  // P(Z > x)

TEST(FastRandom, ZigguratMatchesStandardNormal) {
  SplitMix64 rng(12345);
  const Ziggurat normal;
  constexpr int kN = 4000000;
  double s1 = 0, s2 = 0, s3 = 0, s4 = 0;
  int above[5] = {0, 0, 0, 0, 0};  // |z| > 1, 2, 3, 4, 5
  // 40 bins of width 0.2 over [-4, 4] for a chi-square goodness of fit.
  std::vector<int> bins(40, 0);
  for (int i = 0; i < kN; ++i) {
    const double z = normal(rng);
    s1 += z;
    s2 += z * z;
    s3 += z * z * z;
    s4 += z * z * z * z;
    for (int k = 0; k < 5; ++k) above[k] += std::abs(z) > k + 1;
    const int b = static_cast<int>(std::floor((z + 4.0) / 0.2));
    if (b >= 0 && b < 40) ++bins[static_cast<std::size_t>(b)];
  }
  const double mean = s1 / kN, var = s2 / kN - mean * mean;
  // Standard errors: mean 1/sqrt(N) = 5e-4; variance sqrt(2/N) = 7e-4; skew sqrt(6/N) = 1.2e-3;
  // kurtosis sqrt(24/N) = 2.4e-3. Bounds at ~5 standard errors.
  EXPECT_NEAR(mean, 0.0, 2.5e-3);
  EXPECT_NEAR(var, 1.0, 3.5e-3);
  EXPECT_NEAR(s3 / kN, 0.0, 6e-3);
  EXPECT_NEAR(s4 / kN, 3.0, 2e-2);
  for (int k = 0; k < 5; ++k) {
    const double p = 2.0 * normalTail(k + 1.0);
    const double expected = p * kN, se = std::sqrt(p * (1 - p) * kN);
    EXPECT_NEAR(above[k], expected, 5.0 * se + 2.0) << "|z| > " << k + 1;
  }
  // The tail beyond the ziggurat's base layer (r = 3.44) is sampled exactly, not cut.
  EXPECT_GT(above[3], 0);
  double chi2 = 0.0;
  for (int b = 0; b < 40; ++b) {
    const double lo = -4.0 + 0.2 * b, hi = lo + 0.2;
    const double expected = (normalTail(lo) - normalTail(hi)) * kN;
    chi2 += (bins[static_cast<std::size_t>(b)] - expected) *
            (bins[static_cast<std::size_t>(b)] - expected) / expected;
  }
  // 39 degrees of freedom: P(chi2 > 72) ~ 1e-3.
  EXPECT_LT(chi2, 72.0);
}

TEST(FastRandom, ZigguratPairsMatchStandardNormal) {
  SplitMix64 rng(99);
  const Ziggurat normal;
  constexpr int kN = 1000000;
  double s1 = 0, s2 = 0, cross = 0;
  int above3 = 0;
  for (int i = 0; i < kN; ++i) {
    double a, b;
    normal.pair(rng, a, b);
    s1 += a + b;
    s2 += a * a + b * b;
    cross += a * b;
    above3 += (std::abs(a) > 3) + (std::abs(b) > 3);
  }
  EXPECT_NEAR(s1 / (2 * kN), 0.0, 3e-3);
  EXPECT_NEAR(s2 / (2 * kN), 1.0, 5e-3);
  EXPECT_NEAR(cross / kN, 0.0, 5e-3);  // the two halves are independent
  const double p = 2.0 * normalTail(3.0);
  EXPECT_NEAR(above3, p * 2 * kN, 5.0 * std::sqrt(p * 2 * kN));
}

TEST(FastRandom, RoundedNormalTableMatchesExactProbabilities) {
  for (const double sigma : {0.3, 0.6, 1.5}) {
    const DiscreteNormalTable table(sigma);
    double total = 0.0;
    for (int k = -20; k <= 20; ++k) total += table.probability(k);
    EXPECT_NEAR(total, 1.0, 1e-12);
    const double p0 = 1.0 - 2.0 * normalTail(0.5 / sigma);
    EXPECT_NEAR(table.probability(0), p0, 1e-12);
    EXPECT_NEAR(table.probability(1), table.probability(-1), 1e-15);
    SplitMix64 rng(7);
    std::map<int, int> counts;
    constexpr int kN = 400000;
    for (int i = 0; i < kN; ++i) ++counts[table.sample(static_cast<std::uint32_t>(rng.next()))];
    for (const auto& [k, c] : counts) {
      const double p = table.probability(k);
      EXPECT_NEAR(c, p * kN, 5.0 * std::sqrt(p * (1 - p) * kN) + 2.0) << sigma << " " << k;
    }
  }
  // The extreme inputs land on the extreme shifts that 32 bits can resolve: P(|k| >= 4) =
  // 2.7e-9 (12 of 2^32), P(|k| = 5) = 3e-14 (none).
  const DiscreteNormalTable t(0.6);
  EXPECT_EQ(t.sample(0), -4);
  EXPECT_EQ(t.sample(0xFFFFFFFFu), 4);
  EXPECT_EQ(t.sample(0x80000000u), 0);
}

TEST(FastRandom, StreamsAreDeterministicAndDistinct) {
  SplitMix64 a = SplitMix64::stream(5, 1, 10), b = SplitMix64::stream(5, 1, 10);
  SplitMix64 c = SplitMix64::stream(5, 1, 11), d = SplitMix64::stream(5, 2, 10);
  int same_c = 0, same_d = 0;
  for (int i = 0; i < 1000; ++i) {
    const std::uint64_t x = a.next();
    EXPECT_EQ(x, b.next());
    same_c += x == c.next();
    same_d += x == d.next();
  }
  EXPECT_EQ(same_c, 0);
  EXPECT_EQ(same_d, 0);
  // uniform() in [0, 1), uniformOpen() in (0, 1) with the right mean.
  SplitMix64 r(3);
  double s = 0;
  for (int i = 0; i < 100000; ++i) {
    const double u = r.uniform(), o = r.uniformOpen();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    ASSERT_GT(o, 0.0);
    ASSERT_LT(o, 1.0);
    s += u;
  }
  EXPECT_NEAR(s / 100000, 0.5, 5e-3);
}

}  // namespace
}  // namespace tessera::synth
