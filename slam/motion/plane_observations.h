#pragma once
// What eq. 2 needs of every current plane i: its keypoint matches with plane i' of the previous
// frame as 3D point pairs with their depth-noise whitening, and the two planes Pi_i, Pi_i'.
// Built once per frame from the outputs of stage 2; every later solve and score reads only this.
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_features.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::motion {

/// One keypoint match as 3D points. A motion T (maps current camera-frame points into the
/// previous frame, METHOD.md) explains it when W (prev - T cur) is small.
struct KeypointPair {
  core::Vec3 prev = core::Vec3::Zero();  ///< x_i'^k, previous camera frame, m
  core::Vec3 cur = core::Vec3::Zero();   ///< x_i^k, current camera frame, m
  /// W = L^-1 with L L^T = Sigma_prev + R Sigma_cur R^T (R: the whitening rotation, see
  /// buildPlaneObservations), lower triangular, 1/m: ||W r||^2 is the Mahalanobis distance.
  core::Mat3 whitening = core::Mat3::Identity();
  int match = -1;  ///< index into the matches it came from (-1 for synthetic pairs)
};

/// Pi_i and Pi_i' of eq. 2 and the chart in which q() is measured.
///
/// The paper's q(Pi) = [atan(n_x / n_z), atan(n_y / n_z), d] is singular for n_z = 0, which is
/// every floor and side wall seen by a forward-looking camera (our normals point toward the
/// camera, so n_z < 0 on frontal planes). We measure q in a frame `chart` attached to the
/// current plane: m = chart^T n, q = [atan2(m_x, -m_z), atan2(m_y, -m_z), d], with chart * (0,
/// 0, -1) = n_i. For a frontal plane chart = I and q is the paper's q up to the sign of the two
/// angles (irrelevant in a squared difference); for any plane, q is smooth within 90 deg of n_i,
/// and q(Pi_i) = [0, 0, d_i].
struct PlaneTerm {
  core::Vec3 cur_normal = -core::Vec3::UnitZ();   ///< n of Pi_i (toward the camera)
  double cur_d = 0;                               ///< d of Pi_i, m
  core::Vec3 prev_normal = -core::Vec3::UnitZ();  ///< n of Pi_i'
  double prev_d = 0;                              ///< d of Pi_i', m
  core::Mat3 chart = core::Mat3::Identity();      ///< see above
  /// Multiplier on PlaneMotionOptions::lambda_h for this term (set by buildPlaneObservations
  /// from stable_extent_lambda_h; 1 elsewhere).
  double weight = 1.0;
};

/// How well the data determine a plane's motion, and so which fallback the solve uses.
enum class PlaneMotionStatus {
  /// >= min_matches keypoint matches spread over >= min_spread: all 6 dof from data.
  kMeasured,
  /// An associated previous plane but too few (or collinear) matches: the plane term fixes 2
  /// rotation dof and the distance along the normal; a weak prior (the camera motion prior, or
  /// identity) fills the in-plane translation and the rotation about the normal.
  kPlanePrior,
  /// Neither: the motion is the prior (plus 1-2 matches if any). Such a plane carries no
  /// evidence for or against any motion.
  kUnknown,
};

const char* toString(PlaneMotionStatus s);

/// A plane's own dense motion as a Gaussian term of e_i (PlaneMotionOptions::dense_weight):
/// e += |L delta|^2, delta = [v; w] the left perturbation from T to the motion evaluated (first
/// order: v = t - R R_T^T t_T, w = log(R R_T^T)), L^T L = covariance^-1.
struct DenseMotionTerm {
  core::SE3 T;
  core::Mat6 covariance = core::Mat6::Zero();        ///< of delta: scaled and floored, m, rad
  core::Mat6 sqrt_information = core::Mat6::Zero();  ///< upper L with L^T L = covariance^-1
};

/// The term from a raw dense estimate (track::SegmentMotion's T and information): information
/// x dense_weight, then the floors added to its covariance. nullopt when the result is not
/// positive definite.
std::optional<DenseMotionTerm> makeDenseMotionTerm(const core::SE3& T,
                                                   const core::Mat6& information,
                                                   const PlaneMotionOptions& options);

/// delta of a motion against the term (see DenseMotionTerm).
core::Vec6 denseResidual(const DenseMotionTerm& term, const core::SE3& T);

struct PlaneObservation {
  int plane = -1;       ///< current plane index i
  int prev_plane = -1;  ///< associated previous plane i', -1 if none
  int pixels = 0;       ///< of the current plane
  std::vector<KeypointPair> pairs;
  /// Present when prev_plane >= 0 and the association's Jaccard index reaches
  /// PlaneMotionOptions::min_plane_term_jaccard.
  std::optional<PlaneTerm> plane_term;
  /// The plane's own dense motion (set by the caller; PlaneMotionOptions::dense_weight).
  std::optional<DenseMotionTerm> dense;
  PlaneMotionStatus status = PlaneMotionStatus::kUnknown;

  bool measured() const { return status == PlaneMotionStatus::kMeasured; }
};

/// Status from the data of `o` (pairs, spread, plane term) and the thresholds of `options`.
PlaneMotionStatus classifyObservation(const PlaneObservation& o, const PlaneMotionOptions& options);

/// A pair with its whitening; `R` rotates current-frame covariances into the previous frame.
/// Throws core::ComputeError if the summed covariance is not positive definite.
KeypointPair makeKeypointPair(const core::Vec3& prev, const core::Mat3& cov_prev,
                              const core::Vec3& cur, const core::Mat3& cov_cur,
                              const core::Mat3& R = core::Mat3::Identity(), int match = -1);

/// The plane term of the current plane (n_i, d_i) and its previous plane (n_i', d_i').
PlaneTerm makePlaneTerm(const core::Vec3& cur_normal, double cur_d, const core::Vec3& prev_normal,
                        double prev_d);

/// One observation per current plane, in plane order. A match belongs to plane i when its
/// current keypoint lies on i (and, with options.require_associated_plane, its previous one on
/// i'). `whitening_rotation`: rotation of the expected motion T_{C_t-1 C_t} (the camera motion
/// prior's, or identity): the noise of a current keypoint is rotated by it into the previous
/// frame before summing. Using one fixed rotation for every plane (rather than each plane's own
/// estimate) keeps e_i a fixed function of T; at 30 Hz the rotations of the bodies differ from
/// it by a few degrees, which changes the covariances by a few percent. Throws
/// core::ParameterError if the inputs disagree (plane counts, keypoint indices).
std::vector<PlaneObservation> buildPlaneObservations(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const FrameFeatures& prev_features, const FrameFeatures& cur_features,
    const std::vector<KeypointMatch>& matches, const PlaneAssociation& association,
    const PlaneMotionOptions& options,
    const core::Mat3& whitening_rotation = core::Mat3::Identity());

}  // namespace tessera::motion
