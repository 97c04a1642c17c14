#include "datasets/synth/surface_meshes.h"

#include "slam/render/mesh_builders.h"

namespace tessera::synth {

render::Mesh makeFittedQuad(double size_x, double size_y, std::uint16_t surface_id) {
  render::Mesh m = render::makeQuad(size_x, size_y, surface_id, 1.0);
  for (Eigen::Vector2f& uv : m.uvs) {  // the builder's uvs are metres from the top-left corner
    uv.x() /= static_cast<float>(size_x);
    uv.y() /= static_cast<float>(size_y);
  }
  return m;
}

render::Mesh makeAtlasBox(const core::Vec3& size, std::uint16_t first_surface_id) {
  render::Mesh m = render::makeBox(size, first_surface_id, 1.0);
  const double fw[6] = {size.y(), size.y(), size.x(), size.x(), size.x(), size.x()};
  const double fh[6] = {size.z(), size.z(), size.z(), size.z(), size.y(), size.y()};
  constexpr float kInset = 0.004f;  // ~2 texels of a 512-texel cell
  for (int k = 0; k < 6; ++k) {
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector2f& uv = m.uvs[static_cast<std::size_t>(4 * k + j)];
      const float u = static_cast<float>(uv.x() / fw[k]), v = static_cast<float>(uv.y() / fh[k]);
      uv.x() = (static_cast<float>(k % 3) + kInset + (1.f - 2.f * kInset) * u) / 3.f;
      uv.y() = (static_cast<float>(k / 3) + kInset + (1.f - 2.f * kInset) * v) / 2.f;
    }
  }
  return m;
}

}  // namespace tessera::synth
