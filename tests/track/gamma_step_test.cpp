#include "slam/track/gamma_step.h"

#include <gtest/gtest.h>

#include <random>

namespace tessera::track {
namespace {

// A chain of segments with random shares and coefficients, a few long-range edges.
GammaProblem randomProblem(unsigned seed, int n, double coefficient_scale) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> share(0.001, 0.1),
      e(-coefficient_scale, coefficient_scale), w(0.0, 0.05);
  GammaProblem p;
  p.mu = 1.0;
  for (int i = 0; i < n; ++i) {
    p.share.push_back(share(rng));
    p.linear.push_back(e(rng));
    if (i > 0) p.edges.push_back({i - 1, i, w(rng)});
  }
  for (int i = 0; i + 5 < n; i += 7) p.edges.push_back({i, i + 5, w(rng)});
  return p;
}

// Optimality of a box-constrained convex quadratic: the gradient vanishes at interior points,
// points outward (>= 0 at 0, <= 0 at 1) at the bounds.
void expectKkt(const GammaProblem& p, const std::vector<double>& g, double tol) {
  std::vector<double> grad(g.size(), 0.0);
  for (int i = 0; i < p.size(); ++i) {
    grad[i] = p.share[i] * (p.linear[i] + 2 * p.mu * (g[i] - 0.5));
  }
  for (const auto& e : p.edges) {
    grad[e.a] += 2 * e.w * (g[e.a] - g[e.b]);
    grad[e.b] += 2 * e.w * (g[e.b] - g[e.a]);
  }
  for (size_t i = 0; i < g.size(); ++i) {
    ASSERT_GE(g[i], 0.0);
    ASSERT_LE(g[i], 1.0);
    if (g[i] > 1e-9 && g[i] < 1 - 1e-9) {
      EXPECT_NEAR(grad[i], 0.0, tol) << i;
    } else if (g[i] <= 1e-9) {
      EXPECT_GE(grad[i], -tol) << i;
    } else {
      EXPECT_LE(grad[i], tol) << i;
    }
  }
}

TEST(GammaStep, SingleSegmentClosedForm) {
  GammaProblem p;
  p.share = {0.2};
  p.linear = {0.4};
  p.mu = 1.0;
  // gamma = 1/2 - e / (2 mu)
  EXPECT_NEAR(solveGammaGaussSeidel(p, {1.0}, 10, 0.0)[0], 0.3, 1e-12);
  p.linear = {-5.0};
  EXPECT_EQ(solveGammaGaussSeidel(p, {0.0}, 10, 0.0)[0], 1.0);
  p.linear = {5.0};
  EXPECT_EQ(solveGammaGaussSeidel(p, {1.0}, 10, 0.0)[0], 0.0);
}

TEST(GammaStep, GaussSeidelEqualsCholeskyWhenNoBoundIsActive) {
  const GammaProblem p = randomProblem(3, 60, 0.4);  // |e| < mu: interior solution
  const std::vector<double> chol = solveGammaCholeskyClamp(p);
  int sweeps = 0;
  const std::vector<double> pgs =
      solveGammaGaussSeidel(p, std::vector<double>(60, 1.0), 10000, 1e-13, &sweeps);
  for (double g : chol) {
    ASSERT_GT(g, 0.0);
    ASSERT_LT(g, 1.0);
  }
  for (int i = 0; i < 60; ++i) EXPECT_NEAR(pgs[i], chol[i], 1e-9) << i;
  EXPECT_LT(sweeps, 10000);
}

TEST(GammaStep, GaussSeidelBeatsCholeskyThenClampWithActiveBounds) {
  const GammaProblem p = randomProblem(5, 80, 4.0);  // many segments saturate
  const std::vector<double> chol = solveGammaCholeskyClamp(p);
  const std::vector<double> pgs =
      solveGammaGaussSeidel(p, std::vector<double>(80, 1.0), 10000, 1e-13);
  expectKkt(p, pgs, 1e-9);
  EXPECT_LE(gammaEnergy(p, pgs), gammaEnergy(p, chol) + 1e-15);
  int saturated = 0;
  for (double g : pgs) saturated += (g == 0.0 || g == 1.0);
  EXPECT_GT(saturated, 10);
}

TEST(GammaStep, SegmentWithoutEvidenceFollowsNeighboursOrKeepsItsValue) {
  GammaProblem p;
  p.mu = 1.0;
  p.share = {0.1, 0.0, 0.0};
  p.linear = {5.0, 0.0, 0.0};  // segment 0 is clearly dynamic
  p.edges = {{0, 1, 0.01}};    // 1 follows 0; 2 has nothing
  const std::vector<double> g = solveGammaGaussSeidel(p, {1.0, 1.0, 0.7}, 100, 0.0);
  EXPECT_EQ(g[0], 0.0);
  EXPECT_EQ(g[1], 0.0);
  EXPECT_EQ(g[2], 0.7);
}

TEST(GammaStep, DeterministicAndStartIndependent) {
  const GammaProblem p = randomProblem(9, 50, 3.0);
  const auto a = solveGammaGaussSeidel(p, std::vector<double>(50, 1.0), 10000, 1e-14);
  const auto b = solveGammaGaussSeidel(p, std::vector<double>(50, 1.0), 10000, 1e-14);
  const auto c = solveGammaGaussSeidel(p, std::vector<double>(50, 0.0), 10000, 1e-14);
  EXPECT_EQ(a, b);
  for (int i = 0; i < 50; ++i) EXPECT_NEAR(a[i], c[i], 1e-9);
}

}  // namespace
}  // namespace tessera::track
