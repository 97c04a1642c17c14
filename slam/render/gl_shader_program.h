#pragma once
// The one shader program of the renderer (Lambert + ambient colour, camera z, ids) and its
// uniform locations. Internal to slam/render.
#include "slam/render/gl_api.h"

namespace tessera::render::detail {

class GlShaderProgram {
 public:
  /// Compiles and links; throws core::ComputeError with the GLSL log on failure. The context
  /// must be current.
  explicit GlShaderProgram(const GlApi& gl);

  void use() const { gl_.UseProgram(program_); }

  /// Uniform locations (-1 if the compiler dropped an unused one; GL ignores writes to -1).
  struct Uniforms {
    GLint camera_from_object = -1;  ///< mat4, rigid transform object -> camera frame
    GLint projection = -1;          ///< mat4, see projectionMatrix()
    GLint light_direction = -1;     ///< vec3, unit, camera frame, towards the light
    GLint ambient = -1;             ///< float
    GLint diffuse = -1;             ///< float
    GLint use_face_normals = -1;    ///< int (bool)
    GLint has_texture = -1;         ///< int (bool)
    GLint base_color = -1;          ///< vec3 RGB in [0, 1]
    GLint texture = -1;             ///< sampler2D, unit 0
    GLint instance_id = -1;         ///< uint
  };
  const Uniforms& uniforms() const { return uniforms_; }

 private:
  GLuint compile(GLenum stage, const char* source) const;

  const GlApi& gl_;
  GLuint program_ = 0;
  Uniforms uniforms_;
};

}  // namespace tessera::render::detail
