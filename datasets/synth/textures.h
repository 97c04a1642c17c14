#pragma once
// Procedural textures for synthetic warehouse and office scenes: wood, carpet, concrete, block
// walls, plaster, ceiling tiles, cardboard with printed labels, barcodes and tape, posters,
// metal cabinets, fabric and skin. Every texture comes from a seed (same seed, same pixels) and
// is rich in corners (for ORB) and in gradients (for photometric alignment): no large flat
// areas except for the `plain` kind, for presets that want an untextured surface.
//
// All images are CV_8UC3 in OpenCV's BGR order, u along the columns, v down the rows, row 0 at
// the top of the surface (the up side of a wall, see render::makeQuad).
#include <cstdint>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "datasets/synth/scene.h"
#include "slam/core/se3.h"

namespace tessera::synth {

/// Every kind TextureSpec::kind accepts.
const std::vector<std::string>& textureKinds();
/// "#rrggbb" -> BGR; nullopt when malformed.
std::optional<cv::Vec3b> parseColour(const std::string& hex);
/// Texels per metre of a kind at 640 px image width (TextureSpec::density = 0).
double defaultDensity(const std::string& kind);

/// Texture of a flat surface of width_m x height_m metres, mapped once over it (walls, floor,
/// ceiling, posters): its size in texels is the density times the size, at most 4096 a side.
/// `seed` is the resolved seed (TextureSpec::seed or the derived one); `density_scale`
/// multiplies the density (the generator passes image width / 640, at least 0.25).
cv::Mat makeSurfaceTexture(const TextureSpec& spec, std::uint64_t seed, double width_m,
                           double height_m, double density_scale = 1.0);

/// Atlas of the six faces of a box of `size` metres: 3 x 2 equal cells, face k (makeBox order
/// +x, -x, +y, -y, +z, -z) in column k % 3, row k / 3; each face gets its own print (labels,
/// tape, doors, handles) drawn at its true aspect. See atlas_box.h for the matching mesh.
cv::Mat makeBoxAtlas(const TextureSpec& spec, std::uint64_t seed, const core::Vec3& size,
                     double density_scale = 1.0);

/// A seamlessly tileable texture covering `tile_m` x `tile_m` metres (clothes, skin), for
/// meshes whose uvs repeat in metres (capsules, ellipsoids).
cv::Mat makeTileTexture(const TextureSpec& spec, std::uint64_t seed, double tile_m,
                        double density_scale = 1.0);

}  // namespace tessera::synth
