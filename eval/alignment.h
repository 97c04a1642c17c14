#pragma once
// Least-squares alignment of two point sets (Horn / Kabsch / Umeyama in SVD form).
#include <vector>

#include "slam/core/se3.h"

namespace tessera::eval {

struct Alignment {
  core::Mat3 R = core::Mat3::Identity();
  core::Vec3 t = core::Vec3::Zero();
  double scale = 1.0;
  /// Applies the alignment to a point of the "model" (estimate) set.
  core::Vec3 apply(const core::Vec3& p) const { return scale * (R * p) + t; }
};

/// Finds R, t (and s when with_scale) minimising sum || s R model_i + t - data_i ||^2.
/// Exactly the TUM evaluate_ate.py align(): centre both sets, W = sum model_c data_c^T,
/// SVD of W^T, reflection fixed with diag(1, 1, -1), t = mean(data) - s R mean(model).
/// The scale is Umeyama's, trace(D S) / sigma_model^2 (evo's -as). Needs >= 1 point (3 for a
/// unique rotation); throws core::ComputeError on empty input.
Alignment alignPoints(const std::vector<core::Vec3>& model, const std::vector<core::Vec3>& data,
                      bool with_scale);

}  // namespace tessera::eval
