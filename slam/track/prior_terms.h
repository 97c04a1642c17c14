#pragma once
// The twist-space terms of stage 5 on a left perturbation T <- exp(delta) T, with the
// difference e(T) = log(T Tp^-1) ~ e0 + delta (first order; exact Jacobian J_l^-1(e0) ~ I for
// the sub-degree differences these terms see):
//   G_p per plane: k rho(e' A e), rho(s) = log(1 + s / chi2), A the inverse body covariance;
//   H:             k rho_H(|S e|^2), Huber on the scaled norm.
// Each returns its value and adds its Gauss-Newton H, g (energy ~ E0 + g' delta + delta' H delta /
// 2).
#include "slam/core/se3.h"

namespace tessera::track {

/// Twist difference log(T Tp^-1), [v; w].
core::Vec6 twistDifference(const core::SE3& T, const core::SE3& Tp);

/// |S e| with S = diag(1/st x3, 1/sr x3): a twist difference in units of the scales.
double scaledTwistNorm(const core::Vec6& e, double st, double sr);

/// k log(1 + e' A e / chi2): the Cauchy-type robust Mahalanobis term of G_p.
double addMahalanobisCauchy(const core::SE3& T, const core::SE3& Tp, const core::Mat6& A,
                            double chi2, double k, core::Mat6& H, core::Vec6& g);

/// k huber(|S e|) with S = diag(1/st x3, 1/sr x3), huber(x) = x^2 (x <= d), 2 d x - d^2 beyond.
double addScaledHuber(const core::SE3& T, const core::SE3& Tp, double st, double sr, double delta,
                      double k, core::Mat6& H, core::Vec6& g);

/// Information matrix of a body prior: (covariance + floor)^-1 with the floor
/// diag(ft^2 x3, fr^2 x3); a zero covariance uses the `unknown` sigmas instead of the floor.
core::Mat6 bodyInformation(const core::Mat6& covariance, bool reliable, double floor_t,
                           double floor_r, double unknown_t, double unknown_r);

}  // namespace tessera::track
