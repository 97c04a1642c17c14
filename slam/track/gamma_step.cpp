#include "slam/track/gamma_step.h"

#include <Eigen/SparseCholesky>
#include <algorithm>
#include <cmath>

namespace tessera::track {

namespace {

// Neighbour lists with weights in ascending edge order (built once per solve).
struct Adjacency {
  std::vector<int> begin;  // CSR offsets
  std::vector<int> other;
  std::vector<double> w;
  explicit Adjacency(const GammaProblem& p) {
    const int n = p.size();
    std::vector<int> count(static_cast<size_t>(n) + 1, 0);
    for (const auto& e : p.edges) {
      ++count[static_cast<size_t>(e.a) + 1];
      ++count[static_cast<size_t>(e.b) + 1];
    }
    for (int i = 0; i < n; ++i) count[static_cast<size_t>(i) + 1] += count[static_cast<size_t>(i)];
    begin = count;
    other.resize(static_cast<size_t>(begin.back()));
    w.resize(other.size());
    std::vector<int> fill(begin.begin(), begin.end() - 1);
    for (const auto& e : p.edges) {
      const size_t ia = static_cast<size_t>(fill[static_cast<size_t>(e.a)]++);
      other[ia] = e.b;
      w[ia] = e.w;
      const size_t ib = static_cast<size_t>(fill[static_cast<size_t>(e.b)]++);
      other[ib] = e.a;
      w[ib] = e.w;
    }
  }
};

}  // namespace

double gammaEnergy(const GammaProblem& p, const std::vector<double>& gamma) {
  double e = 0;
  for (int i = 0; i < p.size(); ++i) {
    const size_t k = static_cast<size_t>(i);
    const double d = gamma[k] - 0.5;
    e += p.share[k] * (p.linear[k] * gamma[k] + p.mu * d * d);
  }
  for (const auto& ed : p.edges) {
    const double d = gamma[static_cast<size_t>(ed.a)] - gamma[static_cast<size_t>(ed.b)];
    e += ed.w * d * d;
  }
  return e;
}

std::vector<double> solveGammaGaussSeidel(const GammaProblem& p, std::vector<double> gamma,
                                          int max_sweeps, double tolerance, int* sweeps) {
  const Adjacency adj(p);
  const int n = p.size();
  int s = 0;
  for (; s < max_sweeps; ++s) {
    double change = 0;
    for (int i = 0; i < n; ++i) {
      const size_t k = static_cast<size_t>(i);
      // dE/dgamma_i = n_i (e_i + 2 mu (gamma_i - 1/2)) + 2 sum_j w_ij (gamma_i - gamma_j) = 0
      double num = 0.5 * p.share[k] * (p.mu - p.linear[k]);
      double den = p.share[k] * p.mu;
      for (int a = adj.begin[k]; a < adj.begin[k + 1]; ++a) {
        const size_t m = static_cast<size_t>(a);
        num += adj.w[m] * gamma[static_cast<size_t>(adj.other[m])];
        den += adj.w[m];
      }
      if (!(den > 0.0)) continue;
      const double g = std::clamp(num / den, 0.0, 1.0);
      change = std::max(change, std::abs(g - gamma[k]));
      gamma[k] = g;
    }
    if (change < tolerance) {
      ++s;
      break;
    }
  }
  if (sweeps) *sweeps = s;
  return gamma;
}

std::vector<double> solveGammaCholeskyClamp(const GammaProblem& p) {
  const int n = p.size();
  std::vector<Eigen::Triplet<double>> t;
  Eigen::VectorXd rhs(n);
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    // A tiny diagonal keeps segments without evidence or edges solvable (they end at 1/2 * 0).
    t.emplace_back(i, i, p.share[k] * p.mu + 1e-12);
    rhs(i) = 0.5 * p.share[k] * (p.mu - p.linear[k]);
  }
  for (const auto& e : p.edges) {
    t.emplace_back(e.a, e.a, e.w);
    t.emplace_back(e.b, e.b, e.w);
    t.emplace_back(e.a, e.b, -e.w);
    t.emplace_back(e.b, e.a, -e.w);
  }
  Eigen::SparseMatrix<double> A(n, n);
  A.setFromTriplets(t.begin(), t.end());
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(A);
  const Eigen::VectorXd x = ldlt.solve(rhs);
  std::vector<double> g(static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) g[static_cast<size_t>(i)] = std::clamp(x(i), 0.0, 1.0);
  return g;
}

}  // namespace tessera::track
