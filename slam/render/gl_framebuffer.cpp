#include "slam/render/gl_framebuffer.h"

#include <string>

#include "slam/core/error.h"

namespace tessera::render::detail {

void GlFramebuffer::bind(int width, int height) {
  if (framebuffer_ == 0 || width != width_ || height != height_) allocate(width, height);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl_.Viewport(0, 0, width, height);
}

void GlFramebuffer::allocate(int width, int height) {
  GLint max_size = 0;
  gl_.GetIntegerv(GL_MAX_RENDERBUFFER_SIZE, &max_size);
  if (width > max_size || height > max_size) {
    throw core::ParameterError("render: image " + std::to_string(width) + "x" +
                               std::to_string(height) + " exceeds the GL limit " +
                               std::to_string(max_size));
  }
  release();
  gl_.GenFramebuffers(1, &framebuffer_);
  gl_.BindFramebuffer(GL_FRAMEBUFFER, framebuffer_);
  gl_.GenRenderbuffers(5, buffers_);
  // Depth as R32F camera z written by the shader, not read from the z-buffer: it is exact at the
  // pixel centre (perspective-correct interpolation of an affine attribute) and needs no
  // linearisation. The z-buffer is float too, for the finest occlusion resolution.
  const GLenum formats[5] = {GL_RGBA8, GL_R32F, GL_R16UI, GL_R16UI, GL_DEPTH_COMPONENT32F};
  for (int i = 0; i < 5; ++i) {
    gl_.BindRenderbuffer(GL_RENDERBUFFER, buffers_[i]);
    gl_.RenderbufferStorage(GL_RENDERBUFFER, formats[i], width, height);
    const GLenum attachment = i < 4 ? GL_COLOR_ATTACHMENT0 + i : GL_DEPTH_ATTACHMENT;
    gl_.FramebufferRenderbuffer(GL_FRAMEBUFFER, attachment, GL_RENDERBUFFER, buffers_[i]);
  }
  const GLenum draw[4] = {GL_COLOR_ATTACHMENT0, GL_COLOR_ATTACHMENT1, GL_COLOR_ATTACHMENT2,
                          GL_COLOR_ATTACHMENT3};
  gl_.DrawBuffers(4, draw);
  const GLenum status = gl_.CheckFramebufferStatus(GL_FRAMEBUFFER);
  if (status != GL_FRAMEBUFFER_COMPLETE) {
    throw core::ComputeError("render: offscreen framebuffer incomplete (status " +
                             std::to_string(status) + ")");
  }
  gl_.check("allocating the framebuffer");
  width_ = width;
  height_ = height;
}

void GlFramebuffer::release() {
  if (framebuffer_ != 0) gl_.DeleteFramebuffers(1, &framebuffer_);
  if (buffers_[0] != 0) gl_.DeleteRenderbuffers(5, buffers_);
  framebuffer_ = 0;
  for (GLuint& b : buffers_) b = 0;
  width_ = height_ = 0;
}

void GlFramebuffer::clear() const {
  const GLfloat zero_f[4] = {0.f, 0.f, 0.f, 0.f};
  const GLuint zero_u[4] = {0u, 0u, 0u, 0u};
  const GLfloat far_depth = 1.f;
  gl_.ClearBufferfv(GL_COLOR, kOutputColor, zero_f);
  gl_.ClearBufferfv(GL_COLOR, kOutputDepth, zero_f);
  gl_.ClearBufferuiv(GL_COLOR, kOutputInstance, zero_u);
  gl_.ClearBufferuiv(GL_COLOR, kOutputSurface, zero_u);
  gl_.ClearBufferfv(GL_DEPTH, 0, &far_depth);
}

void GlFramebuffer::read(RenderOutput& out) const {
  // glReadPixels writes tightly packed rows, so a reused mat must be continuous (not an ROI).
  const auto prepare = [this](cv::Mat& m, int type) {
    if (!m.isContinuous()) m.release();
    m.create(height_, width_, type);
  };
  prepare(out.rgb, CV_8UC3);
  prepare(out.depth, CV_32F);
  prepare(out.instance, CV_16U);
  prepare(out.surface, CV_16U);
  // Alignment 1 because BGR rows need not be 4-byte multiples.
  gl_.PixelStorei(GL_PACK_ALIGNMENT, 1);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + kOutputColor);
  gl_.ReadPixels(0, 0, width_, height_, GL_BGR, GL_UNSIGNED_BYTE, out.rgb.data);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + kOutputDepth);
  gl_.ReadPixels(0, 0, width_, height_, GL_RED, GL_FLOAT, out.depth.data);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + kOutputInstance);
  gl_.ReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.instance.data);
  gl_.ReadBuffer(GL_COLOR_ATTACHMENT0 + kOutputSurface);
  gl_.ReadPixels(0, 0, width_, height_, GL_RED_INTEGER, GL_UNSIGNED_SHORT, out.surface.data);
  gl_.check("reading the images back");
}

}  // namespace tessera::render::detail
