#include "slam/render/gl_shader_program.h"

#include <string>
#include <vector>

#include "slam/core/error.h"
#include "slam/render/gl_framebuffer.h"
#include "slam/render/gl_mesh_cache.h"

namespace tessera::render::detail {

namespace {

// Attribute and output locations are bound from the C++ enums before linking (not written into
// the GLSL), so the numbers live in one place.
const char* const kVertexShader = R"glsl(
#version 330 core
in vec3 in_position;
in vec3 in_normal;
in vec3 in_face_normal;
in vec2 in_uv;
in uint in_surface_id;

uniform mat4 u_camera_from_object;
uniform mat4 u_projection;

out vec3 v_position;            // camera frame, metres
out vec3 v_normal;              // camera frame, interpolated vertex normal
flat out vec3 v_face_normal;    // camera frame, geometric normal of the triangle
out vec2 v_uv;
flat out uint v_surface_id;

void main() {
  vec4 p = u_camera_from_object * vec4(in_position, 1.0);
  mat3 R = mat3(u_camera_from_object);  // rigid: the rotation also transforms normals
  v_position = p.xyz;
  v_normal = R * in_normal;
  v_face_normal = R * in_face_normal;
  v_uv = in_uv;
  v_surface_id = in_surface_id;
  gl_Position = u_projection * p;
}
)glsl";

const char* const kFragmentShader = R"glsl(
#version 330 core
in vec3 v_position;
in vec3 v_normal;
flat in vec3 v_face_normal;
in vec2 v_uv;
flat in uint v_surface_id;

uniform vec3 u_light_direction;
uniform float u_ambient;
uniform float u_diffuse;
uniform bool u_use_face_normals;
uniform bool u_has_texture;
uniform vec3 u_base_color;
uniform sampler2D u_texture;
uniform uint u_instance_id;

out vec4 out_color;
out float out_depth;
out uint out_instance;
out uint out_surface;

void main() {
  vec3 n = u_use_face_normals ? v_face_normal : v_normal;
  // Two-sided lighting: light the side the camera sees. The side is decided with the geometric
  // normal, so interpolated vertex normals near a silhouette cannot flip it.
  if (dot(v_face_normal, v_position) > 0.0) n = -n;
  float lambert = max(dot(normalize(n), u_light_direction), 0.0);
  vec3 albedo = u_has_texture ? texture(u_texture, v_uv).rgb : u_base_color;
  out_color = vec4(albedo * (u_ambient + u_diffuse * lambert), 1.0);
  out_depth = v_position.z;
  out_instance = u_instance_id;
  out_surface = v_surface_id;
}
)glsl";

}  // namespace

GlShaderProgram::GlShaderProgram(const GlApi& gl) : gl_(gl) {
  const GLuint vs = compile(GL_VERTEX_SHADER, kVertexShader);
  const GLuint fs = compile(GL_FRAGMENT_SHADER, kFragmentShader);
  program_ = gl_.CreateProgram();
  gl_.AttachShader(program_, vs);
  gl_.AttachShader(program_, fs);
  gl_.BindFragDataLocation(program_, kOutputColor, "out_color");
  gl_.BindFragDataLocation(program_, kOutputDepth, "out_depth");
  gl_.BindFragDataLocation(program_, kOutputInstance, "out_instance");
  gl_.BindFragDataLocation(program_, kOutputSurface, "out_surface");
  gl_.BindAttribLocation(program_, kAttribPosition, "in_position");
  gl_.BindAttribLocation(program_, kAttribNormal, "in_normal");
  gl_.BindAttribLocation(program_, kAttribFaceNormal, "in_face_normal");
  gl_.BindAttribLocation(program_, kAttribUv, "in_uv");
  gl_.BindAttribLocation(program_, kAttribSurfaceId, "in_surface_id");
  gl_.LinkProgram(program_);
  gl_.DeleteShader(vs);  // flagged for deletion; freed with the program
  gl_.DeleteShader(fs);
  GLint ok = GL_FALSE;
  gl_.GetProgramiv(program_, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl_.GetProgramiv(program_, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    gl_.GetProgramInfoLog(program_, static_cast<GLsizei>(log.size()), nullptr, log.data());
    throw core::ComputeError(std::string("render: shader link failed: ") + log.data());
  }
  const auto loc = [this](const char* name) { return gl_.GetUniformLocation(program_, name); };
  uniforms_.camera_from_object = loc("u_camera_from_object");
  uniforms_.projection = loc("u_projection");
  uniforms_.light_direction = loc("u_light_direction");
  uniforms_.ambient = loc("u_ambient");
  uniforms_.diffuse = loc("u_diffuse");
  uniforms_.use_face_normals = loc("u_use_face_normals");
  uniforms_.has_texture = loc("u_has_texture");
  uniforms_.base_color = loc("u_base_color");
  uniforms_.texture = loc("u_texture");
  uniforms_.instance_id = loc("u_instance_id");
  gl_.check("building the shader program");
}

GLuint GlShaderProgram::compile(GLenum stage, const char* source) const {
  const GLuint shader = gl_.CreateShader(stage);
  gl_.ShaderSource(shader, 1, &source, nullptr);
  gl_.CompileShader(shader);
  GLint ok = GL_FALSE;
  gl_.GetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    gl_.GetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<std::size_t>(length > 0 ? length : 1), '\0');
    gl_.GetShaderInfoLog(shader, static_cast<GLsizei>(log.size()), nullptr, log.data());
    gl_.DeleteShader(shader);
    throw core::ComputeError(std::string("render: ") +
                             (stage == GL_VERTEX_SHADER ? "vertex" : "fragment") +
                             " shader compile failed: " + log.data());
  }
  return shader;
}

}  // namespace tessera::render::detail
