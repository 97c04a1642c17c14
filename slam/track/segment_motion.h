#pragma once
// Each plane's own dense motion (ours; an addition to eq. 2's evidence): the segment's pixels
// alone, aligned with the photometric and geometric residuals of R (dense_residuals.h), coarse
// to fine from a starting motion. Stage 3's keypoints see a box face through 10-40 matches at
// 1-1.5 cm of depth noise each; the face's own pixels see it through thousands, so a box moving
// 5-10 mm per frame against the floor, which the keypoints cannot tell from the floor
// (docs/motion.md, "lambda_h"), becomes measurable. Used by the system (stage 3's e_i gets a
// quadratic term around this motion) and by `tessera segment --evaluate`.
#include <opencv2/core.hpp>
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::track {

struct SegmentMotion {
  bool valid = false;  ///< enough residuals on the finest level used and a regular system
  core::SE3 T;         ///< T_prev_cur of the segment's pixels alone
  /// Information of the left-perturbation twist [v; w] about T (chi-square units: the IRLS
  /// Hessian over the robust residual variance), before any scaling or floor.
  core::Mat6 information = core::Mat6::Zero();
  int residuals = 0;  ///< on the finest level used
};

struct SegmentMotionOptions {
  int coarsest_level = 2;  ///< first level (0 = the solver's finest, QVGA at VGA input)
  /// Last level. 1 (160x120 at VGA input): as accurate on the sweeps as level 0 (synthetic
  /// geometric-mean ATE 0.847 against 0.842, real-based 0.983 against 1.012) at a third of
  /// the time (stages 3-4 2.7 against 7.7 ms on push-clear).
  int finest_level = 1;
  int iterations = 3;  ///< at most this many Gauss-Newton steps per level below the coarsest
  /// At most this many on the coarsest level (80x60 at VGA input: a step there costs a quarter
  /// of one on level 1). More steps converge further on the rendered pairs but not on the
  /// presets or the kitchen (8 coarse + 6 finer: docs/motion.md "Session 10").
  int coarsest_iterations = 3;
  /// A level ends early when no segment's step exceeds these (the remaining steps would move
  /// no plane by more than the noise of its best-measured direction).
  double converged_translation = 1e-4;  ///< m
  double converged_rotation = 1e-4;     ///< rad
  int min_residuals = 200;              ///< on the finest level, below: not valid
};

/// Motions of segments 0 .. segments - 1 of `labels` (the current frame's segment index image
/// at input resolution, -1 = none), each started at initial[i], or at alternatives[i] where
/// one is given (`alternatives` empty or of size `segments`) and the segment's pixels agree
/// with it better on the coarsest level: a lower mean Cauchy cost, under the scale of the
/// residuals at initial[i], over at least 80 % as many residuals. Deterministic for any thread
/// count. Throws core::ParameterError when `initial` or `alternatives` has the wrong size or
/// the levels are out of the pyramids' range.
std::vector<SegmentMotion> estimateSegmentMotions(
    const FramePyramid& prev, const FramePyramid& cur, const cv::Mat& labels, int segments,
    const std::vector<core::SE3>& initial, const TrackOptions& track_options,
    const SegmentMotionOptions& options = {},
    const std::vector<std::optional<core::SE3>>& alternatives = {});

}  // namespace tessera::track
