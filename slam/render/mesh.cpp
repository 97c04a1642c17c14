#include "slam/render/mesh.h"

#include <string>

#include "slam/core/error.h"

namespace tessera::render {

void Mesh::validate() const {
  using core::ParameterError;
  const std::size_t n = vertices.size();
  if (n == 0) throw ParameterError("render::Mesh: no vertices");
  if (triangles.empty()) throw ParameterError("render::Mesh: no triangles");
  // Indices are 32-bit; more vertices could not be addressed.
  if (n > 0xFFFFFFFFu) throw ParameterError("render::Mesh: more than 2^32 vertices");
  for (std::size_t i = 0; i < n; ++i) {
    if (!vertices[i].allFinite()) {
      throw ParameterError("render::Mesh: vertex " + std::to_string(i) + " is not finite");
    }
  }
  if (!normals.empty() && normals.size() != n) {
    throw ParameterError("render::Mesh: " + std::to_string(normals.size()) + " normals for " +
                         std::to_string(n) + " vertices (need 0 or one per vertex)");
  }
  for (std::size_t i = 0; i < normals.size(); ++i) {
    if (!normals[i].allFinite() || normals[i].squaredNorm() == 0.0f) {
      throw ParameterError("render::Mesh: normal " + std::to_string(i) + " is zero or not finite");
    }
  }
  if (!uvs.empty() && uvs.size() != n) {
    throw ParameterError("render::Mesh: " + std::to_string(uvs.size()) + " uvs for " +
                         std::to_string(n) + " vertices (need 0 or one per vertex)");
  }
  for (std::size_t i = 0; i < uvs.size(); ++i) {
    if (!uvs[i].allFinite()) {
      throw ParameterError("render::Mesh: uv " + std::to_string(i) + " is not finite");
    }
  }
  for (std::size_t t = 0; t < triangles.size(); ++t) {
    for (std::uint32_t idx : triangles[t]) {
      if (idx >= n) {
        throw ParameterError("render::Mesh: triangle " + std::to_string(t) + " uses vertex " +
                             std::to_string(idx) + " of " + std::to_string(n));
      }
    }
  }
  if (!surface_ids.empty() && surface_ids.size() != triangles.size()) {
    throw ParameterError("render::Mesh: " + std::to_string(surface_ids.size()) +
                         " surface ids for " + std::to_string(triangles.size()) +
                         " triangles (need 0 or one per triangle)");
  }
  if (!texture.empty()) {
    if (texture.type() != CV_8UC3) {
      throw ParameterError("render::Mesh: texture must be CV_8UC3 (BGR), got type " +
                           std::to_string(texture.type()));
    }
    if (uvs.empty()) throw ParameterError("render::Mesh: texture given but no uvs");
  }
}

}  // namespace tessera::render
