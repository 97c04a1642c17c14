#pragma once
// Two rendered RGB-D frames of a textured room with a box, the camera moving between them:
// realistic input (texture, occlusion, exact geometry) for the feature and association tests.
#include <opencv2/core.hpp>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/render/renderer.h"

namespace tessera::testing {

struct RenderedFrame {
  cv::Mat bgr, depth, surface;
  core::SE3 T_world_camera;
};

struct RenderedPair {
  RenderedFrame prev, cur;
  core::Intrinsics K;
  /// Maps previous camera-frame points into the current camera frame (of the static scene).
  core::SE3 T_cur_prev() const { return cur.T_world_camera.inverse() * prev.T_world_camera; }
};

/// A 6 x 5 x 3 m room (floor, four walls) and a 0.8 m box, seen from `camera_prev` and then
/// from `camera_prev * motion`; optionally the box also moves by `box_motion` (world frame).
RenderedPair renderPair(render::Renderer& r, const core::SE3& motion,
                        const core::SE3& box_motion = core::SE3(), int width = 640, int height = 480);

}  // namespace tessera::testing
