#pragma once
// RAII owner of one headless OSMesa OpenGL context (3.3 core profile, llvmpipe or softpipe).
// Internal to slam/render: the Renderer owns exactly one, so there is no process-wide GL state.
#include <string>
#include <vector>

#include "slam/render/gl_api.h"

namespace tessera::render::detail {

class OsmesaContext {
 public:
  /// Creates the context and makes it current on the calling thread. Throws core::ComputeError
  /// when OSMesa cannot create a 3.3 core context (e.g. a Mesa build without gallium).
  OsmesaContext();
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  /// Makes this context current on the calling thread (cheap if it already is). Needed before
  /// every batch of GL calls because another Renderer on the same thread may have switched.
  void makeCurrent();

  /// The entry points of this context.
  const GlApi& gl() const { return gl_; }

  /// "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core Profile) Mesa 22.3.6".
  const std::string& description() const { return description_; }

 private:
  void* context_ = nullptr;  // OSMesaContext, kept opaque so osmesa.h stays out of headers
  // The context needs a default framebuffer to become current; all drawing goes to an FBO, so a
  // single RGBA pixel is enough.
  std::vector<unsigned char> dummy_buffer_ = std::vector<unsigned char>(4, 0);
  GlApi gl_;
  std::string description_;
};

}  // namespace tessera::render::detail
