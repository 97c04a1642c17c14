#pragma once
// The gamma step of stage 5: with xi_c fixed, the static weights of the current frame's
// segments minimise a sparse box-constrained quadratic (docs/track.md derives it from R, G_p,
// G_np and G_r):
//
//   E(gamma) = sum_i n_i [ e_i gamma_i + mu (gamma_i - 1/2)^2 ] + sum_(i,j) w_ij (gamma_i -
//   gamma_j)^2 subject to 0 <= gamma_i <= 1,
//
// n_i >= 0 the segment's pixel share (0: no evidence on this level, the segment follows its
// neighbours), e_i its linear coefficient (data minus reward plus G_p), w_ij >= 0 the smoothness
// weight of edge (i, j). With mu > 0 the problem is strictly convex wherever n_i > 0.
#include <vector>

namespace tessera::track {

struct GammaProblem {
  std::vector<double> share;   ///< n_i
  std::vector<double> linear;  ///< e_i
  struct Edge {
    int a = 0, b = 0;
    double w = 0;
  };
  std::vector<Edge> edges;
  double mu = 1.0;
  int size() const { return static_cast<int>(share.size()); }
};

double gammaEnergy(const GammaProblem& p, const std::vector<double>& gamma);

/// Projected Gauss-Seidel in ascending segment order from `start` (fixed order: deterministic)
/// until the largest change of a sweep is below `tolerance` or `max_sweeps`. A segment with no
/// share and no edge keeps its start value. Converges to the unique constrained minimiser
/// (coordinate descent on a strictly convex quadratic with box constraints).
std::vector<double> solveGammaGaussSeidel(const GammaProblem& p, std::vector<double> start,
                                          int max_sweeps, double tolerance, int* sweeps = nullptr);

/// The paper's recipe for comparison: solve the unconstrained stationarity system with a sparse
/// Cholesky factorisation (Eigen SimplicialLDLT), then clamp to [0, 1]. Equals the constrained
/// minimiser when no bound is active; otherwise only an approximation.
std::vector<double> solveGammaCholeskyClamp(const GammaProblem& p);

}  // namespace tessera::track
