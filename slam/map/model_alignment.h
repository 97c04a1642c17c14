#pragma once
// Stage 6's pose refinement (METHOD.md eq. 9): the static part of the current frame aligned to
// the map's prediction rendered at the previous camera pose,
//   min over xi_c of R(xi_c, gamma = 1 on the static pixels) + H(xi_c),
// at the finest level only, starting from stage 5's solution. The same residuals, pre-weights,
// Cauchy scale rule and H term as the stage-5 solver (slam/track), so the two agree on what a
// good alignment is; only the reference differs (a fused model instead of the last frame).
#include <optional>
#include <string>
#include <vector>

#include "slam/core/se3.h"
#include "slam/map/map_options.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::map {

struct RefinementInput {
  const track::PyramidLevel* model = nullptr;  ///< prediction at the previous pose (buildLevel)
  const track::PyramidLevel* cur = nullptr;    ///< the current frame's finest level
  /// CV_32SC1 of the level's size: 0 for the static pixels to align, -1 for the others.
  cv::Mat static_labels;
  core::SE3 initial;  ///< stage 5's T_prev_cur
  /// H: the odometry prior (or motion model) as T_prev_cur and its weight lambda_c (1 - alpha_s)
  /// (stage 5's TrackResult::prior_weight); nullopt = no H term.
  std::optional<core::SE3> odometry;
  double prior_weight = 0.0;
  /// MapOptions::refine_frame_weight: the previous frame's finest level, the current frame's
  /// segment labels at that level (CV_32SC1) and stage 5's gamma per segment; null = no anchor.
  const track::PyramidLevel* frame_reference = nullptr;
  cv::Mat frame_labels;
  std::vector<double> frame_gamma;
  /// The model's pose in the previous frame's camera frame (T_model_prev) when the model is not
  /// the previous pose's view (a keyframe): `initial` is then T_model_cur, and the anchor's
  /// frame-to-frame motion is frame_chain^-1 initial. nullopt = the model is at the previous
  /// pose.
  std::optional<core::SE3> frame_chain;
};

struct RefinementResult {
  core::SE3 T_prev_cur;  ///< refined, or `initial` when not applied
  bool applied = false;
  std::string message;    ///< why not applied
  double coverage = 0.0;  ///< static pixels with a model depth where they land, at `initial`
  int pixels = 0;         ///< static pixels with a residual at the end
  int iterations = 0;     ///< Gauss-Newton steps taken
  double gain = 1.0;      ///< exposure of the frame over the map's (I_cur ~ gain I_model)
};

/// Throws core::ParameterError when the pointers are null or the sizes disagree.
RefinementResult refineAgainstModel(const RefinementInput& in, const MapOptions& mo,
                                    const track::TrackOptions& o);

}  // namespace tessera::map
