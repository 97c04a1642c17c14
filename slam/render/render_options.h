#pragma once
// Per-frame parameters of render::Renderer: clipping planes and lighting.
#include "slam/core/se3.h"

namespace tessera::render {

/// Per-frame rendering parameters.
struct RenderOptions {
  /// Near clipping plane, metres along the optical axis. Geometry closer than this is cut away.
  /// 0.1 m: below the minimum range of any RGB-D sensor the datasets model (~0.4 m), yet far
  /// enough from 0 to keep the z-buffer's occlusion resolution fine (~2e-5 m at 5 m).
  double near_m = 0.1;
  /// Far clipping plane, metres. 20 m: beyond any indoor room; geometry farther away is not drawn.
  double far_m = 20.0;
  /// Direction from the surfaces towards the (directional) light; normalised internally.
  /// World frame unless `light_in_camera_frame`. Default: from above (z-up world, ROS REP 103)
  /// and a little from the side, so that walls facing different ways get different brightness,
  /// as in a real room, while floors stay well lit.
  core::Vec3 light_direction{0.3, 0.2, 1.0};
  /// Interpret `light_direction` in the camera frame (a light carried by the camera). Off by
  /// default: a world-fixed light keeps a surface's brightness constant as the camera moves,
  /// which is what photometric tracking assumes.
  bool light_in_camera_frame = false;
  /// Ambient term, fraction of the albedo a surface shows when the light does not reach it.
  /// 0.35: shadowed faces stay textured and trackable instead of turning black.
  double ambient = 0.35;
  /// Diffuse (Lambert) weight: colour = albedo * (ambient + diffuse * max(0, n . l)), clamped to
  /// 255. 0.65 so that ambient + diffuse = 1: a face lit head-on shows exactly its albedo.
  double diffuse = 0.65;
  /// Shade with per-triangle (geometric) normals even where the mesh has vertex normals. Off by
  /// default so that capsules and ellipsoids look smooth; planar faces are unaffected.
  bool face_normals = false;

  /// Throws core::ParameterError naming the first invalid field.
  void validate() const;
};

}  // namespace tessera::render
