#include "slam/render/renderer.h"

#include <cmath>
#include <string>

#include "slam/core/error.h"
#include "slam/render/gl_framebuffer.h"
#include "slam/render/gl_mesh_cache.h"
#include "slam/render/gl_shader_program.h"
#include "slam/render/osmesa_context.h"
#include "slam/render/projection.h"

namespace tessera::render {

namespace {

// Poses come from trajectories and optimisers, so allow some drift from orthonormality; the
// check is there to catch garbage (NaN, scaled or sheared matrices), not to demand precision.
constexpr double kPoseTolerance = 1e-4;

void setMatrix(const detail::GlApi& gl, GLint location, const Eigen::Matrix4d& m) {
  // Composed in double on the CPU, rounded to float once: the shader never multiplies two
  // large-offset matrices in float.
  const Eigen::Matrix4f f = m.cast<float>();  // column-major, as GL expects
  gl.UniformMatrix4fv(location, 1, GL_FALSE, f.data());
}

void validateInputs(const std::vector<MeshInstance>& instances, const core::SE3& T_world_camera,
                    const core::Intrinsics& K, const RenderOptions& options) {
  options.validate();
  if (!K.isValid() || !std::isfinite(K.cx) || !std::isfinite(K.cy)) {
    throw core::ParameterError(
        "render: invalid intrinsics (fx, fy, width, height must be positive and all finite)");
  }
  if (!T_world_camera.isValid(kPoseTolerance)) {
    throw core::ParameterError("render: camera pose is not a finite rigid transform");
  }
  for (std::size_t i = 0; i < instances.size(); ++i) {
    if (!instances[i].mesh) {
      throw core::ParameterError("render: instance " + std::to_string(i) + " has no mesh");
    }
    if (!instances[i].T_world_object.isValid(kPoseTolerance)) {
      throw core::ParameterError("render: pose of instance " + std::to_string(i) +
                                 " is not a finite rigid transform");
    }
  }
}

}  // namespace

// Member order matters: the context is declared first so it is destroyed last, and it frees every
// GL object the other members still hold.
struct Renderer::Impl {
  detail::OsmesaContext context;
  detail::GlShaderProgram program{context.gl()};
  detail::GlFramebuffer framebuffer{context.gl()};
  detail::GlMeshCache meshes{context.gl()};
};

Renderer::Renderer() : impl_(std::make_unique<Impl>()) {}
Renderer::~Renderer() = default;
Renderer::Renderer(Renderer&&) noexcept = default;
Renderer& Renderer::operator=(Renderer&&) noexcept = default;

RenderOutput Renderer::render(const std::vector<MeshInstance>& instances,
                              const core::SE3& T_world_camera, const core::Intrinsics& intrinsics,
                              const RenderOptions& options) {
  RenderOutput out;
  renderInto(instances, T_world_camera, intrinsics, options, out);
  return out;
}

void Renderer::renderInto(const std::vector<MeshInstance>& instances,
                          const core::SE3& T_world_camera, const core::Intrinsics& intrinsics,
                          const RenderOptions& options, RenderOutput& output) {
  validateInputs(instances, T_world_camera, intrinsics, options);
  Impl& s = impl();
  s.context.makeCurrent();
  const detail::GlApi& gl = s.context.gl();
  s.meshes.evictExpired();

  s.framebuffer.bind(intrinsics.width, intrinsics.height);
  // Plain z-buffering: no blending (ids must not mix), no culling (rooms are seen from inside,
  // and the y-down projection flips the apparent winding anyway).
  gl.Disable(GL_BLEND);
  gl.Disable(GL_CULL_FACE);
  gl.Enable(GL_DEPTH_TEST);
  gl.DepthFunc(GL_LESS);
  gl.DepthMask(GL_TRUE);
  s.framebuffer.clear();

  const core::SE3 T_camera_world = T_world_camera.inverse();
  const core::Vec3 light =
      (options.light_in_camera_frame ? options.light_direction
                                     : T_camera_world.rotation() * options.light_direction)
          .normalized();
  const auto& u = s.program.uniforms();
  s.program.use();
  setMatrix(gl, u.projection, projectionMatrix(intrinsics, options.near_m, options.far_m));
  gl.Uniform3f(u.light_direction, static_cast<float>(light.x()), static_cast<float>(light.y()),
               static_cast<float>(light.z()));
  gl.Uniform1f(u.ambient, static_cast<float>(options.ambient));
  gl.Uniform1f(u.diffuse, static_cast<float>(options.diffuse));
  gl.Uniform1i(u.use_face_normals, options.face_normals ? 1 : 0);
  gl.Uniform1i(u.texture, 0);
  gl.ActiveTexture(GL_TEXTURE0);

  for (const MeshInstance& instance : instances) {
    const detail::GpuMesh& mesh = s.meshes.get(instance.mesh);
    setMatrix(gl, u.camera_from_object, (T_camera_world * instance.T_world_object).matrix());
    gl.Uniform1ui(u.instance_id, instance.instance_id);
    gl.Uniform1i(u.has_texture, mesh.texture != 0 ? 1 : 0);
    gl.Uniform3f(u.base_color, mesh.base_color_rgb[0], mesh.base_color_rgb[1],
                 mesh.base_color_rgb[2]);
    gl.BindTexture(GL_TEXTURE_2D, mesh.texture);
    gl.BindVertexArray(mesh.vertex_array);
    gl.DrawArrays(GL_TRIANGLES, 0, mesh.vertex_count);
  }
  gl.BindVertexArray(0);
  gl.BindTexture(GL_TEXTURE_2D, 0);
  gl.check("drawing");
  s.framebuffer.read(output);
}

std::string Renderer::description() const { return impl().context.description(); }

std::size_t Renderer::cachedMeshCount() const { return impl().meshes.size(); }

void Renderer::clearCache() {
  impl().context.makeCurrent();
  impl().meshes.clear();
}

Renderer::Impl& Renderer::impl() const {
  if (!impl_) throw core::ComputeError("render: use of a moved-from Renderer");
  return *impl_;
}

}  // namespace tessera::render
