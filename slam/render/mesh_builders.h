#pragma once
// Primitive meshes for synthetic scenes: planar quads and boxes (one surface id per face) and
// smooth non-planar capsules and ellipsoids (surface id 0) standing in for people.
//
// Every builder centres the shape on the object-frame origin, winds triangles counter-clockwise
// seen from the side the normal points to, and scales uvs in metres: one texture repeat covers
// `texture_size_m` x `texture_size_m` of surface, so a texture tiles at a realistic size
// whatever the object's dimensions. The returned meshes have the default base colour; set
// Mesh::texture or Mesh::base_color_bgr afterwards.
#include <cstdint>

#include "slam/core/se3.h"
#include "slam/render/mesh.h"

namespace tessera::render {

/// Rectangle of size_x by size_y metres in the object x-y plane, normal +z, one surface id.
/// Seen from +z with +y up, the texture appears upright and unmirrored, its top-left corner at
/// (-size_x / 2, +size_y / 2). Throws core::ParameterError for non-positive sizes.
Mesh makeQuad(double size_x, double size_y, std::uint16_t surface_id, double texture_size_m = 1.0);

/// Axis-aligned box of the given edge lengths (metres). Its six faces get surface ids
/// first_surface_id + k in the order +x, -x, +y, -y, +z, -z (k = 0..5); on the side faces +z is
/// the texture's up. `inward` flips the normals and windings to face the inside, for a room seen
/// from within (shading is two-sided anyway; this only keeps the normals meaningful).
/// Throws core::ParameterError for non-positive sizes or ids outside [1, 65530] (0 means
/// non-planar and must not be used for a face).
Mesh makeBox(const core::Vec3& size, std::uint16_t first_surface_id, double texture_size_m = 1.0,
             bool inward = false);

/// Capsule along the object z axis: a cylinder of `radius` capped by two hemispheres,
/// `total_length` metres from end to end (>= 2 radius). Smooth vertex normals, surface id 0.
/// `segments` around the axis (>= 3) and `rings` per hemisphere (>= 1) set the tessellation;
/// the defaults keep the silhouette within ~1 % of the radius at negligible cost.
Mesh makeCapsule(double radius, double total_length, int segments = 32, int rings = 8,
                 double texture_size_m = 1.0);

/// Ellipsoid with the given semi-axes (metres) along object x, y, z. Smooth vertex normals,
/// surface id 0. `segments` around z (>= 3), `rings` from pole to pole (>= 2).
Mesh makeEllipsoid(const core::Vec3& semi_axes, int segments = 32, int rings = 16,
                   double texture_size_m = 1.0);

}  // namespace tessera::render
