#include "slam/track/prior_terms.h"

#include <Eigen/Cholesky>
#include <cmath>

namespace tessera::track {

core::Vec6 twistDifference(const core::SE3& T, const core::SE3& Tp) {
  return (T * Tp.inverse()).log();
}

double addMahalanobisCauchy(const core::SE3& T, const core::SE3& Tp, const core::Mat6& A,
                            double chi2, double k, core::Mat6& H, core::Vec6& g) {
  if (!(k > 0.0)) return 0.0;
  const core::Vec6 e = twistDifference(T, Tp);
  const double s = e.dot(A * e);
  // d/ds k log(1 + s/chi2) = k / (chi2 + s); with s ~ e'Ae the quadratic model has Hessian
  // 2 k rho' A (IRLS: the robust weight frozen at the current s).
  const double w = k / (chi2 + s);
  H += 2.0 * w * A;
  g += 2.0 * w * (A * e);
  return k * std::log1p(s / chi2);
}

namespace {
core::Vec6 scales(double st, double sr) {
  core::Vec6 S;
  S << 1 / st, 1 / st, 1 / st, 1 / sr, 1 / sr, 1 / sr;
  return S;
}
}  // namespace

double scaledTwistNorm(const core::Vec6& e, double st, double sr) {
  return scales(st, sr).cwiseProduct(e).norm();
}

double addScaledHuber(const core::SE3& T, const core::SE3& Tp, double st, double sr, double delta,
                      double k, core::Mat6& H, core::Vec6& g) {
  if (!(k > 0.0)) return 0.0;
  const core::Vec6 e = twistDifference(T, Tp);
  const core::Vec6 S = scales(st, sr);
  const double x = scaledTwistNorm(e, st, sr);
  // huber(x) as a function of s = x^2: s (s <= d^2), 2 d sqrt(s) - d^2; rho'(s) = 1 or d / x.
  const double rho_s = x <= delta ? 1.0 : delta / x;
  const core::Vec6 S2 = S.cwiseProduct(S);
  H.diagonal() += 2.0 * k * rho_s * S2;
  g += 2.0 * k * rho_s * S2.cwiseProduct(e);
  return k * (x <= delta ? x * x : 2.0 * delta * x - delta * delta);
}

core::Mat6 bodyInformation(const core::Mat6& covariance, bool reliable, double floor_t,
                           double floor_r, double unknown_t, double unknown_r) {
  const bool known = reliable && covariance.allFinite() && covariance.cwiseAbs().maxCoeff() > 0.0;
  core::Mat6 C =
      known ? core::Mat6(0.5 * (covariance + covariance.transpose())) : core::Mat6::Zero();
  const double t = known ? floor_t : unknown_t, r = known ? floor_r : unknown_r;
  for (int i = 0; i < 3; ++i) {
    C(i, i) += t * t;
    C(i + 3, i + 3) += r * r;
  }
  Eigen::LDLT<core::Mat6> ldlt(C);
  core::Mat6 A = ldlt.solve(core::Mat6::Identity());
  if (!A.allFinite()) {
    A.setZero();
    for (int i = 0; i < 3; ++i) {
      A(i, i) = 1.0 / (t * t);
      A(i + 3, i + 3) = 1.0 / (r * r);
    }
  }
  return 0.5 * (A + A.transpose());
}

}  // namespace tessera::track
