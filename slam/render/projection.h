#pragma once
// The OpenGL projection matrix of a pinhole camera given by core::Intrinsics.
#include <Eigen/Core>

#include "slam/core/intrinsics.h"

namespace tessera::render {

/// Clip-space projection of camera-frame points (computer-vision frame: x right, y down,
/// z forward), for a viewport of intrinsics.width x intrinsics.height.
///
/// Conventions it reconciles:
/// - core::Intrinsics puts pixel centres at integer coordinates, GL at +0.5; so a point that
///   Intrinsics::project sends to (u, v) gets GL window coordinates (u + 0.5, v + 0.5) and lands
///   in pixel (round(u), round(v)).
/// - GL window y grows upwards and glReadPixels returns the lowest row first. Here window y grows
///   with image v, so the first row read back is image row 0: no flip on readback. (This mirrors
///   the image vertically in GL's eyes, which only swaps the apparent triangle winding; the
///   renderer does not cull, so that is harmless.)
/// - clip w = z, and the depth range maps z = near_m to NDC -1 and z = far_m to +1.
/// Exact principal point and fx != fy are supported; there is no skew or distortion.
Eigen::Matrix4d projectionMatrix(const core::Intrinsics& intrinsics, double near_m, double far_m);

}  // namespace tessera::render
