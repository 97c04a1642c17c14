#pragma once
// Camera placement helper for synthetic scenes and tests.
#include "slam/core/se3.h"

namespace tessera::render {

/// Camera-to-world pose of a camera at `eye` looking at `target`, in the computer-vision camera
/// frame (x right, y down, z forward), with image "up" (-y) as close to `up_world` as possible.
/// Throws core::ParameterError if eye == target or the viewing direction is parallel to
/// `up_world` (the roll would be undefined).
core::SE3 lookAt(const core::Vec3& eye, const core::Vec3& target, const core::Vec3& up_world);

}  // namespace tessera::render
