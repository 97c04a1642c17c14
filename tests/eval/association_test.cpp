#include "eval/association.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera::eval {
namespace {

// The O(N*M) algorithm of associate.py, literally, as the oracle.
IndexPairs bruteForceTum(const std::vector<double>& a, const std::vector<double>& b, double offset,
                         double maxd) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> cand;
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (std::abs(a[i] - (b[j] + offset)) < maxd) cand.emplace_back(std::abs(a[i] - (b[j] + offset)), i, j);
  std::sort(cand.begin(), cand.end());
  std::vector<bool> ua(a.size()), ub(b.size());
  IndexPairs out;
  for (auto& [d, i, j] : cand) {
    if (ua[i] || ub[j]) continue;
    ua[i] = ub[j] = true;
    out.emplace_back(i, j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

using Pair = std::pair<std::size_t, std::size_t>;

TEST(AssociateTum, HandExample) {
  const std::vector<double> a{1.00, 1.03, 1.06, 2.00};
  const std::vector<double> b{1.01, 1.02, 1.065, 2.019999, 2.5};
  const IndexPairs p = associateTum(a, b);
  // 1.00-1.01 (0.01), 1.03-1.02 (0.01), 1.06-1.065 (0.005), 2.00-2.019999 (< 0.02)
  ASSERT_EQ(p.size(), 4u);
  EXPECT_EQ(p[0], Pair(0, 0));
  EXPECT_EQ(p[1], Pair(1, 1));
  EXPECT_EQ(p[2], Pair(2, 2));
  EXPECT_EQ(p[3], Pair(3, 3));
}

TEST(AssociateTum, StrictThreshold) {
  EXPECT_TRUE(associateTum({1.0}, {1.5}, 0.0, 0.5).empty());
  EXPECT_EQ(associateTum({1.0}, {1.25}, 0.0, 0.5).size(), 1u);
}

TEST(AssociateTum, MatchesBruteForceOnRandomStamps) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> jitter(-0.015, 0.015);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<double> a, b;
    for (int i = 0; i < 300; ++i) a.push_back(1.3e9 + i / 30.0 + jitter(rng));
    for (int i = 0; i < 400; ++i) b.push_back(1.3e9 + i / 40.0 + jitter(rng));
    std::sort(a.begin(), a.end());
    std::sort(b.begin(), b.end());
    const double offset = trial % 3 == 0 ? 0.01 : 0.0;
    EXPECT_EQ(associateTum(a, b, offset, 0.02), bruteForceTum(a, b, offset, 0.02)) << trial;
  }
}

TEST(AssociateEvo, NearestForShorterListNotOneToOne) {
  const std::vector<double> a{1.0, 2.0, 3.0, 4.0};
  const std::vector<double> b{1.004, 1.006, 3.01};
  // b is shorter: for each b the nearest a within 0.01 (inclusive).
  const IndexPairs p = associateEvo(a, b);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0].first, 0u);
  EXPECT_EQ(p[1].first, 0u);  // not one-to-one
  EXPECT_EQ(p[2].first, 2u);
  EXPECT_EQ(p[2].second, 2u);
}

}  // namespace
}  // namespace tessera::eval
