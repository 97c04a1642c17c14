#pragma once
// The cost e_i(T) of eq. 2 for one plane, evaluated directly (for the pairwise scores f of eq. 3)
// and as Ceres cost functions (for the solves), from the same formulas.
//
// Direction: T is an egocentric motion in METHOD.md's convention, mapping current camera-frame
// points into the previous frame (for the static background T = T_{C_t-1 C_t}). The paper writes
// the keypoint residual as x_i - T x_i', i.e. with the inverse motion; we use
//   r_k = W_k (x_i'^k - T x_i^k)          (whitened, W_k from the keypoints' covariances)
//   q residual = q(Pi_i) - q(T^-T Pi_i'),  T^-T Pi_i' = Pi_i' moved into the current frame
// so that the same T is reported everywhere.
//   e_i(T) = sum_k rho(||r_k||^2) + lambda_h ||q residual||^2,   rho = Huber (Ceres convention)
// in chi-square units: Ceres minimises 1/2 of this.
//
// The Ceres cost functions use the chart T(w, t) = (exp(w) R0, t) around a reference rotation
// R0 (the solve's starting rotation): two 3-vector parameter blocks, exact analytic Jacobians
// (via the SO(3) left Jacobian), no quaternion manifold. The minimiser does not depend on the
// chart; |w| stays at the size of one solve's update, far from the chart's limit |w| = pi.
#include <ceres/cost_function.h>
#include <ceres/sized_cost_function.h>

#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

/// Huber on a squared residual s: s for s <= delta^2, 2 delta sqrt(s) - delta^2 beyond.
double huber(double s, double delta);

/// The weight of a plane term in e_i: lambda_h times the term's own multiplier (the
/// stable-extent weight of buildPlaneObservations). Every evaluation and solve uses this.
inline double planeTermLambda(const PlaneTerm& term, const PlaneMotionOptions& options) {
  return options.lambda_h * term.weight;
}

/// q(Pi_i) - q(T^-T Pi_i') in the term's chart (rad, rad, m), unweighted.
core::Vec3 planeResidual(const PlaneTerm& term, const core::SE3& T);

/// e_i(T) of eq. 2 (chi-square units; 0 for an observation without pairs and plane term).
double planeCost(const PlaneObservation& o, const core::SE3& T, const PlaneMotionOptions& options);

/// One plane's e with a weight (lambda_1 b_ij for a neighbour in the T-step of eq. 3).
struct WeightedObservation {
  const PlaneObservation* observation = nullptr;
  double weight = 1.0;
};

/// sum of weight * e(T).
double motionCost(const std::vector<WeightedObservation>& terms, const core::SE3& T,
                  const PlaneMotionOptions& options);

/// Gauss-Newton Hessian J^T J of motionCost at T in the coordinates of a left perturbation
/// exp(xi) T, xi = [v; w] (core::SE3's twist order). Its inverse is the covariance of xi.
/// Robust terms enter with the Jacobian of their Huber-scaled residual, so keypoints beyond the
/// Huber threshold count less, as in the solve.
core::Mat6 motionHessian(const std::vector<WeightedObservation>& terms, const core::SE3& T,
                         const PlaneMotionOptions& options);

/// Keypoint residuals of one plane: 3 per pair, sqrt(weight) c(s) r with c(s)^2 s = rho(s), so
/// the squared norm of the block is weight * sum rho. Parameter blocks: w (3), t (3). The pairs
/// are referenced, not copied: they must outlive the cost function.
class KeypointsCost : public ceres::CostFunction {
 public:
  KeypointsCost(const KeypointPair* pairs, int count, double weight, double huber_delta,
                const core::Mat3& R0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  const KeypointPair* pairs_;
  int count_;
  double sqrt_weight_;
  double delta_;
  core::Mat3 R0_;
};

/// sqrt(weight lambda_h) times the plane residual. Parameter blocks: w (3), t (3).
class PlaneTermCost : public ceres::SizedCostFunction<3, 3, 3> {
 public:
  PlaneTermCost(const PlaneTerm& term, double weight, const core::Mat3& R0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  PlaneTerm term_;
  double sqrt_weight_;
  core::Mat3 R0_;
};

/// sqrt(weight) L delta of a DenseMotionTerm (L its upper square root of the information).
/// Parameter blocks: w (3), t (3).
class DenseMotionCost : public ceres::SizedCostFunction<6, 3, 3> {
 public:
  DenseMotionCost(const DenseMotionTerm& term, double weight, const core::Mat3& R0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  core::Mat6 L_;
  core::Mat3 RdT_;
  core::Vec3 td_;
  core::Mat3 R0_;
};

/// A Gaussian prior on the motion in the chart: [(w - w_p) / sigma_r; (t - t_p) / sigma_t] with
/// exp(w_p) R0 = the prior's rotation. Linear in the chart, which around R0 is the prior's
/// tangent space up to second order.
class MotionPriorCost : public ceres::SizedCostFunction<6, 3, 3> {
 public:
  MotionPriorCost(const core::SE3& prior, double sigma_translation, double sigma_rotation,
                  const core::Mat3& R0);
  bool Evaluate(double const* const* parameters, double* residuals,
                double** jacobians) const override;

 private:
  core::Vec3 w_p_, t_p_;
  double inv_sigma_t_, inv_sigma_r_;
};

}  // namespace tessera::motion
