#include "slam/render/gl_mesh_cache.h"

#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "slam/core/error.h"

namespace tessera::render::detail {

namespace {

// One vertex per triangle corner (vertices are not shared): the face normal and the surface id
// are per triangle, and flat varyings take them from one corner, so every triangle needs its own
// copies. The meshes the renderer draws are small, so the memory cost does not matter.
struct GpuVertex {
  float position[3];
  float normal[3];
  float face_normal[3];
  float uv[2];
  std::uint32_t surface_id;
};
static_assert(sizeof(GpuVertex) == 48, "GpuVertex must be tightly packed");

void copy3(const Eigen::Vector3f& v, float* out) {
  out[0] = v.x();
  out[1] = v.y();
  out[2] = v.z();
}

std::vector<GpuVertex> expandVertices(const Mesh& mesh) {
  std::vector<GpuVertex> out;
  out.reserve(mesh.triangles.size() * 3);
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const auto& tri = mesh.triangles[t];
    const Eigen::Vector3f& a = mesh.vertices[tri[0]];
    const Eigen::Vector3f& b = mesh.vertices[tri[1]];
    const Eigen::Vector3f& c = mesh.vertices[tri[2]];
    Eigen::Vector3f face = (b - a).cross(c - a);
    // A degenerate triangle covers no pixel; any unit normal keeps the shader free of NaNs.
    face = face.squaredNorm() > 0.f ? face.normalized() : Eigen::Vector3f::UnitZ();
    const std::uint32_t sid = mesh.surface_ids.empty() ? 0u : mesh.surface_ids[t];
    for (std::uint32_t idx : tri) {
      GpuVertex v{};
      copy3(mesh.vertices[idx], v.position);
      copy3(mesh.normals.empty() ? face : mesh.normals[idx].normalized(), v.normal);
      copy3(face, v.face_normal);
      if (!mesh.uvs.empty()) {
        v.uv[0] = mesh.uvs[idx].x();
        v.uv[1] = mesh.uvs[idx].y();
      }
      v.surface_id = sid;
      out.push_back(v);
    }
  }
  return out;
}

}  // namespace

const GpuMesh& GlMeshCache::get(const std::shared_ptr<const Mesh>& mesh) {
  auto it = entries_.find(mesh.get());
  if (it != entries_.end()) {
    if (it->second.source.lock() == mesh) return it->second;
    release(it->second);
    entries_.erase(it);
  }
  return entries_.emplace(mesh.get(), upload(mesh)).first->second;
}

void GlMeshCache::evictExpired() {
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (it->second.source.expired()) {
      release(it->second);
      it = entries_.erase(it);
    } else {
      ++it;
    }
  }
}

void GlMeshCache::clear() {
  for (auto& kv : entries_) release(kv.second);
  entries_.clear();
}

GpuMesh GlMeshCache::upload(const std::shared_ptr<const Mesh>& mesh_ptr) const {
  const Mesh& mesh = *mesh_ptr;
  mesh.validate();
  const std::vector<GpuVertex> vertices = expandVertices(mesh);
  if (vertices.size() > static_cast<std::size_t>(INT32_MAX)) {
    throw core::ParameterError("render::Mesh: too many triangles for one draw call");
  }

  GpuMesh g;
  g.source = mesh_ptr;
  g.vertex_count = static_cast<GLsizei>(vertices.size());
  for (int c = 0; c < 3; ++c) g.base_color_rgb[c] = mesh.base_color_bgr[2 - c] / 255.0f;

  if (!mesh.texture.empty()) {
    GLint max_size = 0;
    gl_.GetIntegerv(GL_MAX_TEXTURE_SIZE, &max_size);
    if (mesh.texture.cols > max_size || mesh.texture.rows > max_size) {
      throw core::ParameterError("render::Mesh: texture " + std::to_string(mesh.texture.cols) +
                                 "x" + std::to_string(mesh.texture.rows) +
                                 " exceeds the GL limit " + std::to_string(max_size));
    }
  }

  gl_.GenVertexArrays(1, &g.vertex_array);
  gl_.BindVertexArray(g.vertex_array);
  gl_.GenBuffers(1, &g.vertex_buffer);
  gl_.BindBuffer(GL_ARRAY_BUFFER, g.vertex_buffer);
  gl_.BufferData(GL_ARRAY_BUFFER, static_cast<GLsizeiptr>(vertices.size() * sizeof(GpuVertex)),
                 vertices.data(), GL_STATIC_DRAW);
  const auto offset = [](std::size_t bytes) { return reinterpret_cast<const void*>(bytes); };
  const GLsizei stride = sizeof(GpuVertex);
  gl_.EnableVertexAttribArray(kAttribPosition);
  gl_.VertexAttribPointer(kAttribPosition, 3, GL_FLOAT, GL_FALSE, stride,
                          offset(offsetof(GpuVertex, position)));
  gl_.EnableVertexAttribArray(kAttribNormal);
  gl_.VertexAttribPointer(kAttribNormal, 3, GL_FLOAT, GL_FALSE, stride,
                          offset(offsetof(GpuVertex, normal)));
  gl_.EnableVertexAttribArray(kAttribFaceNormal);
  gl_.VertexAttribPointer(kAttribFaceNormal, 3, GL_FLOAT, GL_FALSE, stride,
                          offset(offsetof(GpuVertex, face_normal)));
  gl_.EnableVertexAttribArray(kAttribUv);
  gl_.VertexAttribPointer(kAttribUv, 2, GL_FLOAT, GL_FALSE, stride,
                          offset(offsetof(GpuVertex, uv)));
  gl_.EnableVertexAttribArray(kAttribSurfaceId);
  // The I variant keeps the id an integer end to end (a float attribute would be exact too, up
  // to 2^24, but an integer cannot be perturbed by interpolation at all).
  gl_.VertexAttribIPointer(kAttribSurfaceId, 1, GL_UNSIGNED_INT, stride,
                           offset(offsetof(GpuVertex, surface_id)));
  gl_.BindVertexArray(0);

  if (!mesh.texture.empty()) {
    // Tightly packed rows so no unpack row length is needed.
    const cv::Mat texels = mesh.texture.isContinuous() ? mesh.texture : mesh.texture.clone();
    gl_.GenTextures(1, &g.texture);
    gl_.BindTexture(GL_TEXTURE_2D, g.texture);
    gl_.PixelStorei(GL_UNPACK_ALIGNMENT, 1);
    // Rows go up in memory order, so texture t = 0 is the image's first row: v runs down the
    // image, as Mesh::uvs documents. GL_BGR makes the sampled .rgb true RGB.
    gl_.TexImage2D(GL_TEXTURE_2D, 0, GL_RGB8, texels.cols, texels.rows, 0, GL_BGR, GL_UNSIGNED_BYTE,
                   texels.data);
    // Bilinear without mipmaps: the level-0 image must be complete on its own.
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MIN_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAG_FILTER, GL_LINEAR);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_S, GL_REPEAT);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_WRAP_T, GL_REPEAT);
    gl_.TexParameteri(GL_TEXTURE_2D, GL_TEXTURE_MAX_LEVEL, 0);
    gl_.BindTexture(GL_TEXTURE_2D, 0);
  }
  gl_.check("uploading a mesh");
  return g;
}

void GlMeshCache::release(GpuMesh& m) const {
  if (m.texture != 0) gl_.DeleteTextures(1, &m.texture);
  if (m.vertex_buffer != 0) gl_.DeleteBuffers(1, &m.vertex_buffer);
  if (m.vertex_array != 0) gl_.DeleteVertexArrays(1, &m.vertex_array);
  m = GpuMesh{};
}

}  // namespace tessera::render::detail
