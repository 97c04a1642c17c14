#include "slam/motion/multimotion_options.h"

#include <cmath>
#include <string>

#include "slam/core/error.h"

namespace tessera::motion {

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw core::ParameterError(std::string("MultimotionOptions.") + field + " " + what);
}

bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

void MultimotionOptions::validate() const {
  require(positive(plane.huber_delta), "plane.huber_delta", "must be positive");
  require(nonNegative(plane.lambda_h), "plane.lambda_h", "must be non-negative");
  require(nonNegative(plane.dense_weight), "plane.dense_weight", "must be >= 0");
  require(positive(plane.dense_sigma_floor_translation), "plane.dense_sigma_floor_translation",
          "must be positive");
  require(positive(plane.dense_sigma_floor_rotation_deg), "plane.dense_sigma_floor_rotation_deg",
          "must be positive");
  require(positive(plane.dense_measured_sigma), "plane.dense_measured_sigma", "must be positive");
  require(plane.dense_coarsest_iterations >= 1, "plane.dense_coarsest_iterations", "must be >= 1");
  require(plane.dense_iterations >= 1, "plane.dense_iterations", "must be >= 1");
  require(nonNegative(plane.stable_extent_lambda_h), "plane.stable_extent_lambda_h",
          "must be non-negative (0: off)");
  require(std::isfinite(plane.stable_extent_ratio) && plane.stable_extent_ratio > 0.0 &&
              plane.stable_extent_ratio <= 1.0,
          "plane.stable_extent_ratio", "must be in (0, 1]");
  require(plane.min_matches >= 3, "plane.min_matches", "must be >= 3 (a rigid fit needs 3 points)");
  require(nonNegative(plane.min_spread), "plane.min_spread", "must be non-negative");
  require(std::isfinite(plane.min_plane_term_jaccard) && plane.min_plane_term_jaccard >= 0.0 &&
              plane.min_plane_term_jaccard <= 1.0,
          "plane.min_plane_term_jaccard", "must be in [0, 1]");
  require(positive(plane.prior_sigma_translation), "plane.prior_sigma_translation",
          "must be positive");
  require(positive(plane.prior_sigma_rotation_deg), "plane.prior_sigma_rotation_deg",
          "must be positive");
  require(plane.max_iterations >= 1, "plane.max_iterations", "must be >= 1");
  require(positive(plane.function_tolerance), "plane.function_tolerance", "must be positive");
  require(positive(prior.inlier_chi2), "prior.inlier_chi2", "must be positive");
  require(std::isfinite(prior.confidence) && prior.confidence > 0.0 && prior.confidence < 1.0,
          "prior.confidence", "must be in (0, 1)");
  require(prior.min_iterations >= 1, "prior.min_iterations", "must be >= 1");
  require(prior.max_iterations >= prior.min_iterations, "prior.max_iterations",
          "must be >= prior.min_iterations");
  require(nonNegative(prior.min_sample_spread), "prior.min_sample_spread", "must be non-negative");
  require(prior.min_inliers >= 3, "prior.min_inliers", "must be >= 3");
  require(prior.refine_rounds >= 0, "prior.refine_rounds", "must be >= 0");
  require(nonNegative(lambda_1), "lambda_1", "must be non-negative");
  require(std::isfinite(lambda_2), "lambda_2", "must be finite");
  require(nonNegative(tau), "tau", "must be non-negative (0 = hard 0/1 scores)");
  require(std::isfinite(merge_threshold) && merge_threshold > 0.0 && merge_threshold < 1.0,
          "merge_threshold", "must be in (0, 1)");
  require(max_iterations >= 1, "max_iterations", "must be >= 1");
  require(nonNegative(b_tolerance), "b_tolerance", "must be non-negative");
  require(nonNegative(weak_plane_margin), "weak_plane_margin", "must be non-negative");
  require(nonNegative(merge_disconnected_max_sigma), "merge_disconnected_max_sigma",
          "must be non-negative");
  require(std::isfinite(history_decay) && history_decay >= 0.0 && history_decay < 1.0,
          "history_decay", "must be in [0, 1) (0 = off)");
  require(baseline_frames == 0 || baseline_frames >= 2, "baseline_frames",
          "must be 0 (off) or >= 2");
  require(nonNegative(min_coupling), "min_coupling", "must be non-negative");
  require(calibration_frames >= 0, "calibration_frames", "must be >= 0 (0 = off)");
  require(std::isfinite(calibration_quantile) && calibration_quantile > 0.0 &&
              calibration_quantile <= 0.5,
          "calibration_quantile", "must be in (0, 0.5]");
  require(calibration_min_samples >= 1, "calibration_min_samples", "must be >= 1");
}

}  // namespace tessera::motion
