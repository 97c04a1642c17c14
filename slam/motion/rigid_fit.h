#pragma once
// Closed-form rigid fit of 3D point pairs (Kabsch / Umeyama without scale): the minimal solver of
// the rigid-body RANSAC and its initial guess.
#include <optional>

#include "slam/core/se3.h"

namespace tessera::motion {

/// The T minimising sum_k w_k ||prev_k - T cur_k||^2 over `count` pairs (weights: nullptr = all
/// 1). nullopt for fewer than 3 pairs, non-positive total weight, or points that are (nearly)
/// collinear, where the rotation about their line is undetermined.
std::optional<core::SE3> fitRigidTransform(const core::Vec3* cur, const core::Vec3* prev, int count,
                                           const double* weights = nullptr);

}  // namespace tessera::motion
