#pragma once
// Stage 3: the egocentric motion T_i of every plane (eq. 2), solved with Ceres. The same solver
// runs the coupled T-step of eq. 3 (a plane plus weighted neighbours) and the refinement of the
// rigid-body priors (a body's inlier keypoints plus its planes).
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion_cost.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

/// A Gaussian prior on a motion, for the dof the data leave open.
struct MotionPrior {
  core::SE3 T;                      ///< mean (current -> previous camera frame)
  double sigma_translation = 0.05;  ///< m
  double sigma_rotation = 0.05;     ///< rad
};

/// The weak prior of PlaneMotionOptions around `mean` (the camera motion prior if the caller
/// has one: an unobserved plane is then assumed static; identity otherwise: a 30 Hz camera
/// moves little).
MotionPrior weakMotionPrior(const PlaneMotionOptions& options, const core::SE3& mean = core::SE3());

struct MotionSolve {
  core::SE3 T;
  double cost = 0;         ///< motionCost(terms, T): chi-square units, without the prior
  int iterations = 0;      ///< Ceres iterations
  bool converged = false;  ///< Ceres reported convergence (not only the iteration limit)
};

/// Minimises sum_terms weight e(T) (+ the prior, if given) from `initial` by Levenberg-Marquardt
/// in the chart (exp(w) R0, t) around initial's rotation; single-threaded Ceres, so the result
/// depends only on the inputs. With no data and no prior it returns `initial` unchanged.
MotionSolve solveMotion(const std::vector<WeightedObservation>& terms, const core::SE3& initial,
                        const MotionPrior* prior, const PlaneMotionOptions& options);

/// The motion of one plane and where it came from.
struct PlaneMotion {
  /// Egocentric motion T_i: maps the plane's current camera-frame points into the previous
  /// camera frame (the camera motion relative to the plane's body; METHOD.md, eq. 1).
  core::SE3 T;
  PlaneMotionStatus status = PlaneMotionStatus::kUnknown;
  int matches = 0;  ///< keypoint pairs in e_i
  double cost = 0;  ///< e_i(T) at the reported T
  /// The plane's own optimum (the b = 0 solve, prior included for weak planes) ...
  core::SE3 own_T;
  /// ... e_i there: e_i^* of the pairwise scores ...
  double own_cost = 0;
  /// ... and the Gauss-Newton Hessian of e_i there, in the left twist exp(xi) own_T
  /// (motionHessian): how well the plane's own data fix each dof (rank 3 for a bare plane term).
  core::Mat6 own_information = core::Mat6::Zero();
  int solver_iterations = 0;  ///< Ceres iterations summed over all solves of this plane
  /// The plane's own dense motion term where e_i had one (PlaneObservation::dense): what its
  /// pixels alone say, for diagnostics (`tessera segment --evaluate`).
  std::optional<DenseMotionTerm> dense;
};

/// Step 1 (b = 0): every plane alone, from T = identity (the paper's start). Planes without a
/// measured motion get the weak prior around `motion_prior` (or identity). With `parallel` the
/// planes are spread over cv::parallel_for_; results are identical either way.
std::vector<PlaneMotion> estimatePlaneMotions(const std::vector<PlaneObservation>& observations,
                                              const PlaneMotionOptions& options,
                                              const std::optional<core::SE3>& motion_prior = {},
                                              bool parallel = true);

}  // namespace tessera::motion
