#pragma once
// Stage 5 (METHOD.md, eq. 4-8): joint camera tracking and static/dynamic segmentation.
//
//   min over xi_c, gamma in [0,1]^(P+S) of  R(xi_c, gamma) + G(xi_c, gamma) + H(xi_c)
//
// solved coarse to fine on a QVGA pyramid, alternating iteratively reweighted Gauss-Newton on
// the camera motion and the closed-form gamma update over the segments of the current frame.
//
//   track::JointTracker tracker(options);
//   track::FramePyramid prev = track::FramePyramid::build(bgr0, depth0, K, options);
//   track::FramePyramid cur = track::FramePyramid::build(bgr1, depth1, K, options);
//   track::TrackInput in{&prev, &cur, &seg1, priors, odometry, warm_start};
//   const track::TrackResult r = tracker.track(in);
//   pose1 = pose0 * r.T_prev_cur;  r.gamma[i] per segment, r.pixelGamma(seg1) per pixel
//
// Conventions (as slam/motion): every motion is "egocentric", T_prev_cur maps current
// camera-frame points into the previous camera frame, twists are [v; w]. Residuals are formed
// by warping the current frame's pixels into the previous frame (StaticFusion's direction), so
// gamma lives on the current frame's segments, which is what the labels of frame t need.
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/segment/frame_segmentation.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::track {

/// What stage 4 says about the planes of the current frame (G_p and the E_p smoothness).
struct SegmentPriors {
  /// Per plane of the current segmentation: index into `bodies`, or -1 (no motion prior: G_p
  /// does not act on it; only R and G_r decide).
  std::vector<int> body_of_plane;
  struct Body {
    core::SE3 T;                                 ///< egocentric motion prior xi~_m
    core::Mat6 covariance = core::Mat6::Zero();  ///< of xi in exp(xi) T; zero = unknown
    bool reliable = false;                       ///< RANSAC found enough inliers
    /// A second estimate of the motion offered only as a start of the solve
    /// (initial_from_bodies), e.g. the body's dense-refined motion; never a term of the cost.
    std::optional<core::SE3> start_T;
  };
  std::vector<Body> bodies;
  /// G_r's weight in [0, 1] per edge of the current frame's plane graph, in its edge order:
  /// b_ij, as discounted by motion::smoothnessWeight in the pipeline; empty = all 1 (variants
  /// without multimotion).
  std::vector<double> plane_edge_b;
  /// Per plane: multi-frame motion evidence of its track (frames accumulated, 0 = none, and the
  /// Mahalanobis d^2 of its accumulated displacement; slam/system/plane_motion_history.h).
  /// Empty = none (the history term of TrackOptions then does nothing).
  std::vector<int> history_frames;
  std::vector<double> history_d2;
  /// Per segment: the evidence (TrackResult::evidence) the same surface ended the previous
  /// frame with, NaN = none. Empty = none. Added x TrackOptions::temporal_decay to this frame's
  /// evidence (a decaying sum of per-frame log-odds).
  std::vector<double> carried_evidence;
  /// Per plane: its own dense motion T_prev_cur from stage 3 (motion::PlaneObservation::dense,
  /// the plane's pixels alone), nullopt = none. Empty = none; else one entry per plane. Only the
  /// ratio gate's margin (TrackOptions::ratio_margin_quantile) reads it.
  std::vector<std::optional<core::SE3>> plane_motions;
};

struct TrackInput {
  const FramePyramid* prev = nullptr;  ///< reference frame t-1
  const FramePyramid* cur = nullptr;   ///< frame t
  /// Stage 1 of frame t at the input resolution (segment labels, graphs); its label image is
  /// resampled to the pyramid levels by the tracker. May be null only with
  /// options.estimate_gamma = false (dense-static: gamma is then empty).
  const segment::FrameSegmentation* segmentation = nullptr;
  SegmentPriors priors;
  /// The odometry prior xi~_c as T_prev_cur (H term); nullopt = no H term.
  std::optional<core::SE3> odometry;
  /// True when `odometry` is a measurement (wheel odometry, the paper's prior); false for a
  /// motion model standing in for one (the `ours` variant's constant velocity), which does not
  /// gate the candidates of TrackOptions::initial_from_bodies.
  bool odometry_measured = true;
  /// Starting motion (warm start: the prior, or the previous frame's motion).
  core::SE3 initial;
};

/// Wall-clock milliseconds.
struct TrackTimings {
  double setup_ms = 0;  ///< label resampling, pre-weights
  double solve_ms = 0;  ///< all levels: Gauss-Newton + gamma steps
  double total_ms = 0;
  /// Per pyramid level, index 0 = finest (sums to about solve_ms).
  std::vector<double> level_ms;
};

struct TrackResult {
  core::SE3 T_prev_cur;
  /// gamma per segment of the current frame (0 = dynamic, 1 = static), size P + S.
  std::vector<double> gamma;
  /// Share of valid pixels whose segment has gamma >= options.static_threshold (alpha_s).
  double static_share = 1.0;
  /// Per segment: the linear coefficient of its gamma in the last gamma step at the finest
  /// level (> 0 pushes to dynamic; carried evidence included), NaN where the segment had no
  /// residual there. What the next frame carries over (SegmentPriors::carried_evidence).
  std::vector<double> evidence;
  /// Weight the H term ended with, lambda_c (1 - alpha_s) (0 without odometry).
  double prior_weight = 0;
  int gauss_newton_iterations = 0;  ///< over all levels
  /// TrackOptions::initial_from_bodies: the solve started at a body prior, not at
  /// TrackInput::initial.
  bool started_at_body_prior = false;
  /// TrackOptions::restart_static_share: solves run again after the first (0 without a
  /// collapse), and whether the result is one of them (timings.total_ms then covers every
  /// solve of the frame, the other timings the kept solve's).
  int restarts = 0;
  bool restarted = false;
  /// False when the solve could not be trusted (too few valid residuals at the finest level);
  /// T_prev_cur is then the odometry prior if given, else `initial`.
  bool valid = true;
  std::string message;  ///< why not valid
  TrackTimings timings;
  /// Per-pixel gamma of the current frame at the segmentation's resolution (CV_32F, NaN where
  /// the segment label is -1).
  cv::Mat pixelGamma(const segment::FrameSegmentation& seg) const;
};

/// Per pixel the value of its segment (CV_32F; NaN where the label is outside `value`).
cv::Mat segmentValueImage(const cv::Mat& labels, const std::vector<double>& value);

class JointTracker {
 public:
  /// Throws core::ParameterError for invalid options.
  explicit JointTracker(const TrackOptions& options = {});
  /// Throws core::ParameterError when the input pointers are null or sizes disagree.
  /// Deterministic for any thread count.
  TrackResult track(const TrackInput& input);
  const TrackOptions& options() const { return options_; }

 private:
  TrackOptions options_;
};

}  // namespace tessera::track
