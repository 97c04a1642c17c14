#pragma once
// Stage 4's memory: the relative motion of every pair of measured planes, accumulated along
// their plane tracks (MultimotionOptions::history_decay).
//
// Why. A box that slides 2 mm per frame past the floor moves well inside one frame pair's noise
// (f ~ 1-5 chi-square units against lambda_2 = 30 for a floor with ~60 keypoints at 2-3 m), so
// the per-frame test of eq. 3 merges it with the floor, frame after frame (synthetic
// `pass-behind`: 44 of 123 bodies held the floor and the moving stack). Its relative motion
// keeps its direction for many frames while the noise does not: summed over k frames the
// displacement grows as k and its standard deviation as sqrt(k), so the test's non-centrality
// grows as k.
//
// What. For planes i, j of frame t with own optima T_i, T_j (the b = 0 solve, information H_i,
// H_j), the relative motion delta_t = log(T_j T_i^-1) (a twist in the previous camera frame,
// zero when the two move together) has covariance H_i^-1 + H_j^-1. Along the association
// (PlaneObservation::prev_plane of both planes) the history keeps an exponentially weighted sum
//   D_t = a R^T D_{t-1} + delta_t,   C_t = a^2 R^T C_{t-1} R + cov(delta_t)
// (R: the previous camera step's rotation, so that D stays in the current coordinates; a: the
// decay, effective window 1 / (1 - a) frames), and the statistic D^T C^-1 D is chi-square with
// 6 dof whenever the two planes moved together over the window, whatever a, so it is compared
// with the same lambda_2 as the per-frame f. A pair whose track breaks (either plane without
// an associated previous plane, or not measured) starts again.
//
// Only the keypoints and the plane term feed the history, not a plane's dense term
// (PlaneObservation::dense): a plane's dense motion errs the same way frame after frame
// (docs/motion.md, session 10), so its sum grows like the signal. Measured on the synthetic
// presets with decay 0.9: pairs of planes of one instance reached a median / 95th percentile
// of 12 / 165 (long-loop) with the dense term in, 2.5 / 9.7 without it (chi-square 6: 5.3 /
// 12.6). A plane's keypoint-only motion is one more small solve per plane (keypointEvidence).
//
// Twists of different frames are added in the first order of the BCH series: exact for the
// small per-frame relative motions this is for (a few mm, < 1 deg).
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {

/// The accumulated relative motion of one pair of planes.
struct PairMotionSum {
  core::Vec6 sum = core::Vec6::Zero();         ///< D, twist [v; w] of plane j relative to i
  core::Mat6 covariance = core::Mat6::Zero();  ///< C
  int frames = 0;  ///< frame pairs summed (before decay); 0 = the pair was not measured
};

class RelativeMotionHistory {
 public:
  RelativeMotionHistory() = default;

  /// The history of the current frame: for every pair of measured planes, this frame's relative
  /// motion plus the previous history of their associated previous planes (decayed by `decay`
  /// and rotated by `step_rotation`, the rotation of the camera motion T_{C_t-1 C_t} of this
  /// step, which the next update uses to carry the sums into its frame). `previous` may be null
  /// (a fresh start). decay in [0, 1); 0 keeps only the current frame. With `parallel` the
  /// planes' keypoint-only solves run over cv::parallel_for_ (the same result either way).
  static RelativeMotionHistory update(const RelativeMotionHistory* previous,
                                      const std::vector<PlaneObservation>& observations,
                                      const std::vector<PlaneMotion>& motions, double decay,
                                      const core::Mat3& step_rotation,
                                      const PlaneMotionOptions& options, bool parallel = true);

  /// Planes of the frame the history was built for.
  int planes() const { return planes_; }
  /// The pair's sums, or null if either plane was not measured. Order of i, j does not matter
  /// for the statistic; `sum` is j relative to i for i < j.
  const PairMotionSum* pair(int i, int j) const;
  /// D^T C^-1 D of the pair (chi-square, 6 dof, under "one motion"); 0 without a pair.
  double statistic(int i, int j) const;

 private:
  int index(int i, int j) const;  // i < j

  int planes_ = 0;
  core::Mat3 step_rotation_ = core::Mat3::Identity();
  std::vector<PairMotionSum> pairs_;  // upper triangle, row-major; frames 0 = no pair
};

/// A plane's motion from its keypoints and plane term alone (its dense term left out), solved
/// from its own optimum, with that solve's information; without a dense term own_T and
/// own_information unchanged; with a dense term and fewer than min_matches keypoints, zero
/// information (no evidence for the history).
struct PlaneEvidence {
  core::SE3 T;
  core::Mat6 information = core::Mat6::Zero();
};
PlaneEvidence keypointEvidence(const PlaneObservation& observation, const PlaneMotion& motion,
                               const PlaneMotionOptions& options);

/// The chi-square statistic x^T C^-1 x for a 6-dof twist and its covariance (a tiny relative
/// ridge keeps it finite when some direction is unobserved by both planes); 0 if C is not
/// positive definite.
double twistStatistic(const core::Vec6& x, const core::Mat6& C);

}  // namespace tessera::motion
