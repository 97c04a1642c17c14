#include "slam/render/gl_api.h"

#include <cstdio>

#include "slam/core/error.h"

namespace tessera::render::detail {

void GlApi::load(GlProcResolver resolve) {
  // reinterpret_cast between function-pointer types is well defined; the pointer is only called
  // through its true type.
#define TESSERA_RENDER_GL_LOAD(type, name)                                               \
  name = reinterpret_cast<type>(resolve("gl" #name));                                    \
  if (name == nullptr) {                                                                 \
    throw core::ComputeError("render: OpenGL entry point gl" #name " is not available"); \
  }
  TESSERA_RENDER_GL_FUNCTIONS(TESSERA_RENDER_GL_LOAD)
#undef TESSERA_RENDER_GL_LOAD
}

void GlApi::check(const std::string& what) const {
  const GLenum first = GetError();
  if (first == GL_NO_ERROR) return;
  // Drain: GL keeps one flag per error kind, and a stale flag would be blamed on the next call.
  for (int i = 0; i < 16 && GetError() != GL_NO_ERROR; ++i) {
  }
  char code[16];
  std::snprintf(code, sizeof(code), "0x%04X", first);
  throw core::ComputeError("render: " + what + ": OpenGL error " + code);
}

}  // namespace tessera::render::detail
