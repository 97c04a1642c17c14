#pragma once
// Rendered RGB-D frame pairs of a textured room with several boxes, where the camera and every
// box may move differently between the two instants: ground truth for the multimotion tests
// and the motion benchmark (true camera motion, true egocentric motion of each box, and the
// rigid body each rendered surface belongs to).
#include <cstdint>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/render/renderer.h"
#include "tests/motion/rendered_pair.h"

namespace tessera::testing {

struct SceneBox {
  core::Vec3 size = core::Vec3::Constant(0.8);  ///< edge lengths, m
  core::SE3 pose_prev;                          ///< object-to-world at the first instant
  core::SE3 pose_cur;                           ///< ... and at the second
  bool textured = true;                         ///< false: plain grey (no keypoints on its faces)
};

struct MultibodyScene {
  std::vector<SceneBox> boxes;
  core::SE3 camera_prev;  ///< T_world_camera at the first instant
  core::SE3 camera_cur;   ///< ... at the second
  bool room = true;       ///< draw the 6 x 5 x 3 m room (floor and walls, surfaces 1-6)
  /// A textured quad wall of this size at `wall_pose` instead of / besides the room (0: none).
  double wall_size = 0.0;
  core::SE3 wall_pose;  ///< object-to-world of the quad (normal = object +z), static
};

struct MultibodyPair {
  RenderedFrame prev, cur;
  core::Intrinsics K;
  MultibodyScene scene;

  /// T_{C_t-1 C_t}: current camera-frame points into the previous frame (static world).
  core::SE3 cameraMotion() const;
  /// Egocentric motion of box k (eq. 1): T_{O_t-1 C_t-1}^-1 T_{O_t C_t}.
  core::SE3 egocentricMotion(int box) const;
  /// Ground-truth body of a rendered surface id: 0 = static (room, wall), 1 + k = box k, -1 =
  /// nothing drawn.
  static int bodyOfSurface(int surface);
};

/// Box k's faces get surface ids 11 + 10 k ... 16 + 10 k; the room 1-6, the wall 7.
MultibodyPair renderMultibody(render::Renderer& renderer, const MultibodyScene& scene,
                              int width = 640, int height = 480);

/// A world-frame motion of a box about its own centre: rotate by yaw_deg about world z, then
/// translate by `translation` (world frame). Returns the new pose.
core::SE3 moveBox(const core::SE3& pose, const core::Vec3& translation, double yaw_deg);

/// The standard test scene: the room, the camera at 1.5 m looking slightly down at two 0.7-0.8 m
/// boxes 2-2.5 m ahead standing on the floor, everything at rest (set poses_cur / camera_cur to
/// make things move).
MultibodyScene twoBoxScene();

}  // namespace tessera::testing
