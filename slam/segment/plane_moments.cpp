#include "slam/segment/plane_moments.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

namespace tessera::segment {

core::Mat3 PlaneMoments::covariance() const {
  const double inv = 1.0 / n;
  const double mx = sx * inv, my = sy * inv, mz = sz * inv;
  core::Mat3 c;
  c(0, 0) = sxx * inv - mx * mx;
  c(0, 1) = c(1, 0) = sxy * inv - mx * my;
  c(0, 2) = c(2, 0) = sxz * inv - mx * mz;
  c(1, 1) = syy * inv - my * my;
  c(1, 2) = c(2, 1) = syz * inv - my * mz;
  c(2, 2) = szz * inv - mz * mz;
  return c;
}

double PlaneMoments::planeMse() const {
  if (n < 3) return 0.0;
  return std::max(0.0, smallestEigenvalue(covariance()));
}

core::Vec3 PlaneMoments::normal(double lambda) const {
  core::Mat3 c = covariance();
  c.diagonal().array() -= lambda;
  // The eigenvector spans the null space of C - lambda I: it is orthogonal to every row, so the
  // cross product of two rows gives it; take the best-conditioned of the three pairs.
  const core::Vec3 r0 = c.row(0), r1 = c.row(1), r2 = c.row(2);
  const core::Vec3 a = r0.cross(r1), b = r0.cross(r2), d = r1.cross(r2);
  const double na = a.squaredNorm(), nb = b.squaredNorm(), nd = d.squaredNorm();
  core::Vec3 n = na >= nb && na >= nd ? a : (nb >= nd ? b : d);
  const double len2 = std::max({na, nb, nd});
  if (!(len2 > 0.0)) {
    // Degenerate (all eigenvalues equal, e.g. fewer than 3 distinct points): any direction is as
    // good; the viewing direction keeps the orientation rule meaningful.
    n = core::Vec3::UnitZ();
  } else {
    n /= std::sqrt(len2);
  }
  return n.dot(centroid()) > 0.0 ? -n : n;
}

namespace {

// Trigonometric solution of the characteristic cubic (A = q I + p B, B traceless, eigenvalues
// q + 2 p cos(phi + 2 pi k / 3), det B = 2 cos 3 phi): accurate for repeated eigenvalues, where
// Newton's method stalls, but it needs acos and cos.
double smallestEigenvalueTrig(const core::Mat3& a) {
  const double p1 = a(0, 1) * a(0, 1) + a(0, 2) * a(0, 2) + a(1, 2) * a(1, 2);
  const double q = a.trace() / 3.0;
  const double d0 = a(0, 0) - q, d1 = a(1, 1) - q, d2 = a(2, 2) - q;
  const double p2 = d0 * d0 + d1 * d1 + d2 * d2 + 2.0 * p1;
  if (p2 <= 0.0) return q;  // a multiple of the identity
  const double p = std::sqrt(p2 / 6.0);
  const double ip = 1.0 / p;
  const double b00 = d0 * ip, b11 = d1 * ip, b22 = d2 * ip;
  const double b01 = a(0, 1) * ip, b02 = a(0, 2) * ip, b12 = a(1, 2) * ip;
  const double det =
      b00 * (b11 * b22 - b12 * b12) - b01 * (b01 * b22 - b12 * b02) + b02 * (b01 * b12 - b11 * b02);
  const double phi = std::acos(std::clamp(det * 0.5, -1.0, 1.0)) / 3.0;
  constexpr double kTwoPiOver3 = 2.0943951023931954923;
  return q + 2.0 * p * std::cos(phi + kTwoPiOver3);
}

}  // namespace

double smallestEigenvalue(const core::Mat3& a) {
  // Newton's method on the characteristic polynomial f(l) = l^3 - c2 l^2 + c1 l - c0, started at
  // 0. For a positive semi-definite matrix f is increasing and concave left of its smallest root
  // (the inflection is at the mean eigenvalue), so the iterates increase monotonically toward it
  // without overshoot, and converge quadratically when the smallest eigenvalue is well separated
  // - the planar case this is called for, in the merge loop. No transcendental functions: about
  // 4x cheaper than the trigonometric form, which remains the fallback for repeated roots.
  const double c2 = a(0, 0) + a(1, 1) + a(2, 2);
  const double c1 = a(0, 0) * a(1, 1) - a(0, 1) * a(0, 1) + a(0, 0) * a(2, 2) - a(0, 2) * a(0, 2) +
                    a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2);
  const double c0 = a(0, 0) * (a(1, 1) * a(2, 2) - a(1, 2) * a(1, 2)) -
                    a(0, 1) * (a(0, 1) * a(2, 2) - a(1, 2) * a(0, 2)) +
                    a(0, 2) * (a(0, 1) * a(1, 2) - a(1, 1) * a(0, 2));
  if (c0 <= 0.0) return 0.0;  // singular (or rounding below zero): points exactly on a plane
  double l = 0.0;
  double df = c1;
  for (int it = 0; it < 12; ++it) {
    const double f = ((l - c2) * l + c1) * l - c0;
    df = (3.0 * l - 2.0 * c2) * l + c1;
    if (!(df > 0.0)) break;
    const double step = -f / df;
    l += step;
    if (step <= 1e-13 * l) break;
  }
  // f'(l1) = (l2 - l1)(l3 - l1): small when the smallest root is (nearly) repeated.
  if (!(df > 1e-4 * c2 * c2)) return smallestEigenvalueTrig(a);
  return l;
}

PlaneFit fitPlane(const PlaneMoments& m, bool accurate) {
  PlaneFit f;
  f.centroid = m.centroid();
  f.covariance = m.covariance();
  Eigen::SelfAdjointEigenSolver<core::Mat3> es;
  if (accurate) {
    es.compute(f.covariance);
  } else {
    es.computeDirect(f.covariance);
  }
  // Eigenvalues come sorted ascending.
  const core::Vec3 ev = es.eigenvalues();
  core::Vec3 n = es.eigenvectors().col(0).normalized();
  if (n.dot(f.centroid) > 0.0) n = -n;
  f.normal = n;
  f.d = -n.dot(f.centroid);
  f.mse = std::max(0.0, ev(0));
  const double sum = ev.sum();
  f.curvature = sum > 0.0 ? f.mse / sum : 0.0;
  return f;
}

}  // namespace tessera::segment
