#pragma once
// Stage 4: multimotion segmentation of the planes into rigid bodies (eq. 3) and the egocentric
// motion prior of every body.
//
//   min over {T_i}, {b_ij} of  sum_i e_i(T_i) + lambda_1 sum_{E_p} b_ij f(T_i, T_j)
//                              - lambda_2 sum_{E_p} b_ij + tau sum_{E_p} H(b_ij)
// (H(b) = b ln b + (1 - b) ln(1 - b), the entropy regulariser; see merge_scores.h for f), by
// alternation from T_i = I, b = 0 (the paper's start):
//   T-step: every T_i alone minimises e_i(T) + lambda_1 sum_j b_ij e_j(T) (Ceres, eq. 2 terms);
//   b-step: b_ij = sigmoid((lambda_2 - lambda_1 f_ij) / tau) in closed form;
// then planes with b_ij > 0.9 are merged into bodies (rigid_bodies.h) and every body's motion
// prior is fitted by RANSAC (rigid_body_prior.h). With MultimotionOptions::history_decay > 0,
// every f (edges, unions, disconnected merges) is at least the chi-square of the pair's
// relative motion summed along the plane tracks (relative_motion_history.h): pass each result's
// `history` to the next frame's call.
//
//   const auto obs = motion::buildPlaneObservations(seg0, seg1, f0, f1, matches, assoc, opt.plane);
//   const motion::MultimotionResult r = motion::segmentMultimotion(obs, seg1.plane_graph, opt);
//   for (const auto& body : r.bodies) body.prior.T;  // egocentric motion of the body
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/merge_scores.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_observations.h"
#include "slam/motion/relative_motion_history.h"
#include "slam/motion/rigid_bodies.h"
#include "slam/motion/rigid_body_prior.h"
#include "slam/motion/statistic_calibration.h"
#include "slam/segment/frame_segmentation.h"
#include "slam/segment/region_graph.h"

namespace tessera::motion {

/// Wall-clock milliseconds per step.
struct MultimotionTimings {
  double observations_ms = 0;  ///< building PlaneObservations (the overload from stage 2 only)
  double plane_motion_ms = 0;  ///< first T-step: every plane alone (eq. 2), and the pairs' history
  double joint_ms = 0;         ///< the b-steps and the further, coupled T-steps (eq. 3)
  double grouping_ms = 0;      ///< connected components
  double priors_ms = 0;        ///< RANSAC, refinement and covariance of every body
  double total_ms = 0;
};

struct RigidBody {
  std::vector<int> planes;  ///< current plane indices, ascending
  RigidBodyPrior prior;     ///< motion prior xi~_m (as T), covariance, inliers, keypoints
};

struct MultimotionResult {
  /// Per plane: the final T-step motion (coupled to merged neighbours), status, costs.
  std::vector<PlaneMotion> planes;
  /// One per E_p edge, in the plane graph's order: f and the final b.
  std::vector<PlaneEdgeScore> edges;
  /// The rigid bodies, ordered by their smallest plane index.
  std::vector<RigidBody> bodies;
  /// Body index of every plane.
  std::vector<int> body_of_plane;
  /// The pairwise relative-motion history of this frame's planes (empty with
  /// MultimotionOptions::history_decay 0): pass it to the next frame's call.
  RelativeMotionHistory history;
  /// This frame's raw statistics, for the caller's StatisticCalibration (push them after the
  /// call; the next frame's scales come from them).
  StatisticSamples samples;
  /// The divisors this frame's statistics were given (f in `edges` is already divided).
  StatisticScales scales;
  int t_steps = 0;               ///< T-steps run (<= options.max_iterations)
  double merge_threshold = 0.9;  ///< the options' b^, for the summary
  MultimotionTimings timings;

  /// Printable multi-line report: counts, one line per body (planes, motion, inliers, standard
  /// deviations), timings.
  std::string summary() const;
};

/// Runs the alternation, the grouping and the priors on prepared observations (one per current
/// plane) over `plane_graph` (E_p of the current frame). `motion_prior`: the camera motion prior
/// T_{C_t-1 C_t} if the caller has one (odometry); it is the mean of the weak prior of planes
/// whose motion is not measured. `history`: the previous frame's MultimotionResult::history
/// (its planes are this frame's PlaneObservation::prev_plane), or null for a fresh start; used
/// only with MultimotionOptions::history_decay > 0. `baseline`: this frame's long-baseline pairs
/// (PlaneBaseline::compare, over the same planes), or null. `scales`: the divisors of the
/// frame's statistics (StatisticCalibration::scales; the default changes nothing). Throws
/// core::ParameterError for invalid options or a graph (or baseline) that does not match the
/// observations. Deterministic for any thread count.
MultimotionResult segmentMultimotion(const std::vector<PlaneObservation>& observations,
                                     const segment::RegionGraph& plane_graph,
                                     const MultimotionOptions& options = {},
                                     const std::optional<core::SE3>& motion_prior = {},
                                     const RelativeMotionHistory* history = nullptr,
                                     const RelativeMotionHistory* baseline = nullptr,
                                     const StatisticScales& scales = {});

/// Extra evidence a caller adds to the observations before the solve (e.g. each plane's own
/// dense motion, system/dense_plane_terms.h, which the motion library cannot compute itself).
using ObservationHook = std::function<void(std::vector<PlaneObservation>&)>;

/// The same from the outputs of stages 1-2 (builds the observations first; the prior's
/// rotation, if given, is also the whitening rotation of buildPlaneObservations), then runs
/// `add_evidence` on them if given; timings.observations_ms covers both.
MultimotionResult segmentMultimotion(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const FrameFeatures& prev_features, const FrameFeatures& cur_features,
    const std::vector<KeypointMatch>& matches, const PlaneAssociation& association,
    const MultimotionOptions& options = {}, const std::optional<core::SE3>& motion_prior = {},
    const ObservationHook& add_evidence = {}, const RelativeMotionHistory* history = nullptr,
    const RelativeMotionHistory* baseline = nullptr, const StatisticScales& scales = {});

}  // namespace tessera::motion
