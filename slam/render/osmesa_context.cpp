#include "slam/render/osmesa_context.h"

// osmesa.h pulls in the legacy GL/gl.h; it must not leak into other translation units, where the
// core-profile glcorearb.h is the only GL header.
#include <GL/osmesa.h>

#include "slam/core/error.h"

namespace tessera::render::detail {

namespace {

GlProc resolveOsmesa(const char* name) { return OSMesaGetProcAddress(name); }

}  // namespace

OsmesaContext::OsmesaContext() {
  // 3.3 core is everything the renderer needs (integer and float colour targets, flat varyings,
  // multiple render targets); Mesa hands out the highest version it supports (4.5 on llvmpipe).
  const int attribs[] = {OSMESA_FORMAT,
                         OSMESA_RGBA,
                         OSMESA_DEPTH_BITS,
                         0,
                         OSMESA_STENCIL_BITS,
                         0,
                         OSMESA_PROFILE,
                         OSMESA_CORE_PROFILE,
                         OSMESA_CONTEXT_MAJOR_VERSION,
                         3,
                         OSMESA_CONTEXT_MINOR_VERSION,
                         3,
                         0};
  OSMesaContext ctx = OSMesaCreateContextAttribs(attribs, nullptr);
  if (ctx == nullptr) {
    throw core::ComputeError(
        "render: OSMesaCreateContextAttribs failed to create an OpenGL 3.3 core context "
        "(needs Mesa's gallium OSMesa, libosmesa6 >= 17)");
  }
  context_ = ctx;
  makeCurrent();
  gl_.load(&resolveOsmesa);
  const auto str = [this](GLenum e) {
    const GLubyte* s = gl_.GetString(e);
    return s ? std::string(reinterpret_cast<const char*>(s)) : std::string("?");
  };
  description_ = str(GL_RENDERER) + ", OpenGL " + str(GL_VERSION);
}

OsmesaContext::~OsmesaContext() {
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (ctx == nullptr) return;
  // Unbind first so the thread is not left with a dangling current context. Destroying the
  // context frees every GL object it owns (nothing is shared between contexts).
  if (OSMesaGetCurrentContext() == ctx) OSMesaMakeCurrent(nullptr, nullptr, 0, 0, 0);
  OSMesaDestroyContext(ctx);
}

void OsmesaContext::makeCurrent() {
  auto* ctx = static_cast<OSMesaContext>(context_);
  if (OSMesaGetCurrentContext() == ctx) return;
  if (!OSMesaMakeCurrent(ctx, dummy_buffer_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw core::ComputeError("render: OSMesaMakeCurrent failed");
  }
}

}  // namespace tessera::render::detail
