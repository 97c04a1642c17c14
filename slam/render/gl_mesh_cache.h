#pragma once
// GPU copies of render::Mesh (vertex array + texture), uploaded once and kept per mesh.
// Internal to slam/render. GL objects are deleted when evicted; whatever is still cached when the
// Renderer dies is freed with its context.
#include <cstddef>
#include <memory>
#include <unordered_map>

#include "slam/render/gl_api.h"
#include "slam/render/mesh.h"

namespace tessera::render::detail {

/// Attribute locations shared by the uploader and the vertex shader.
enum VertexAttribute : GLuint {
  kAttribPosition = 0,
  kAttribNormal = 1,
  kAttribFaceNormal = 2,
  kAttribUv = 3,
  kAttribSurfaceId = 4,
};

struct GpuMesh {
  GLuint vertex_array = 0;
  GLuint vertex_buffer = 0;
  GLuint texture = 0;  ///< 0 when the mesh is untextured
  GLsizei vertex_count = 0;
  float base_color_rgb[3] = {0.f, 0.f, 0.f};  ///< albedo in [0, 1], RGB order as the shader wants
  std::weak_ptr<const Mesh> source;           ///< detects a destroyed mesh whose address is reused
};

class GlMeshCache {
 public:
  explicit GlMeshCache(const GlApi& gl) : gl_(gl) {}

  /// The GPU copy of `mesh`, uploading it (after Mesh::validate) if it is not cached or the cached
  /// entry belongs to a destroyed mesh at the same address. The context must be current.
  const GpuMesh& get(const std::shared_ptr<const Mesh>& mesh);
  /// Deletes the entries whose mesh has been destroyed.
  void evictExpired();
  /// Deletes every entry.
  void clear();
  std::size_t size() const { return entries_.size(); }

 private:
  GpuMesh upload(const std::shared_ptr<const Mesh>& mesh) const;
  void release(GpuMesh& m) const;

  const GlApi& gl_;
  std::unordered_map<const Mesh*, GpuMesh> entries_;
};

}  // namespace tessera::render::detail
