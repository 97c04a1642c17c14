#pragma once
// Meshes whose uvs map one generated texture exactly once over a surface, so large surfaces
// (walls, floors) show no visible repetition and every box face gets its own print.
#include <cstdint>

#include "slam/core/se3.h"
#include "slam/render/mesh.h"

namespace tessera::synth {

/// render::makeQuad with uvs spanning [0, 1] x [0, 1] over the quad (texture top-left at
/// (-size_x / 2, +size_y / 2), upright seen from +z).
render::Mesh makeFittedQuad(double size_x, double size_y, std::uint16_t surface_id);

/// render::makeBox whose face k samples cell (k % 3, k / 3) of a 3 x 2 atlas (textures.h
/// makeBoxAtlas), inset by a fraction of a cell so that bilinear sampling never bleeds into the
/// neighbouring face.
render::Mesh makeAtlasBox(const core::Vec3& size, std::uint16_t first_surface_id);

}  // namespace tessera::synth
