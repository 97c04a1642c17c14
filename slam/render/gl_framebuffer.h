#pragma once
// The offscreen render target: four colour attachments (colour, metric depth, instance id,
// surface id) plus a float z-buffer, resized on demand. Internal to slam/render.
#include "slam/render/gl_api.h"
#include "slam/render/renderer.h"

namespace tessera::render::detail {

/// Fragment-shader output locations, one per attachment.
enum FramebufferOutput : GLuint {
  kOutputColor = 0,     ///< RGBA8, shaded colour
  kOutputDepth = 1,     ///< R32F, camera-frame z in metres (0 = background)
  kOutputInstance = 2,  ///< R16UI, instance id
  kOutputSurface = 3,   ///< R16UI, surface id
};

class GlFramebuffer {
 public:
  explicit GlFramebuffer(const GlApi& gl) : gl_(gl) {}

  /// Binds the target for drawing at width x height, (re)allocating it if the size changed, and
  /// sets the viewport. The context must be current.
  void bind(int width, int height);
  /// Sets every buffer to 0 and the z-buffer to the far plane.
  void clear() const;
  /// Copies the four buffers into `out` (row 0 = image top, see projectionMatrix), allocating
  /// only when its mats do not already have the right size and type.
  void read(RenderOutput& out) const;

 private:
  void allocate(int width, int height);
  void release();

  const GlApi& gl_;
  GLuint framebuffer_ = 0;
  GLuint buffers_[5] = {0, 0, 0, 0, 0};  // the four outputs, then the z-buffer
  int width_ = 0;
  int height_ = 0;
};

}  // namespace tessera::render::detail
