#pragma once
// The egocentric motion prior xi~_m of one planar rigid body (METHOD.md stage 4): RANSAC with
// 3-point rigid fits over all keypoint matches of the body's planes, refined on the inliers by
// the eq. 2 solver with the body's plane terms as additional constraints, with a Gauss-Newton
// covariance. The dense solver (stage 5, G_p) compares the camera motion with these priors.
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

struct RigidBodyPrior {
  /// The body's egocentric motion T(xi~_m): maps its current camera-frame points into the
  /// previous camera frame (= T_{C_t-1 C_t} for the static background).
  core::SE3 T;
  /// Covariance of xi in exp(xi) T, xi = [v; w] (m^2, m rad, rad^2): the inverse Gauss-Newton
  /// Hessian of the refinement (plus the weak prior when the body is not reliable). Directions
  /// the data do not constrain get variances of at least 1e6.
  core::Mat6 covariance = core::Mat6::Identity();
  int keypoints = 0;        ///< keypoint matches of the body's planes
  int inliers = 0;          ///< of them, consistent with T (whitened chi-square test)
  double inlier_ratio = 0;  ///< inliers / keypoints (0 without keypoints)
  int iterations = 0;       ///< RANSAC samples drawn
  /// RANSAC found at least min_inliers inliers. When false, T is the eq. 2 solve over all the
  /// body's data with the weak prior (a body of weak planes, or too few consistent matches).
  bool reliable = false;
  /// A reliable body's motion solved on the inliers and plane terms plus its planes' dense
  /// terms (RigidBodyPriorOptions::dense_refinement): the best per-frame estimate of its
  /// egocentric motion (object tracks, `tessera segment`). It has no covariance of its own:
  /// the dense terms' errors are systematic, so T's keypoint covariance is the honest bound.
  /// nullopt when unreliable or no plane has a dense term.
  std::optional<core::SE3> dense_T;
};

/// `planes`: the body's observations (all of them, measured or not). `initial`: the starting
/// motion of the fallback solve (the body's T-step motion). `weak_prior`: see reliable.
/// `seed`: of this body's sampler (the caller derives it from the options' seed and the body
/// index). Deterministic.
RigidBodyPrior estimateRigidBodyPrior(const std::vector<const PlaneObservation*>& planes,
                                      const core::SE3& initial, const MotionPrior& weak_prior,
                                      std::uint64_t seed, const RigidBodyPriorOptions& options,
                                      const PlaneMotionOptions& plane_options);

/// Seed of body `index` from the options' seed (SplitMix64 of the pair): distinct bodies get
/// unrelated streams.
std::uint64_t bodySeed(std::uint64_t seed, int index);

}  // namespace tessera::motion
