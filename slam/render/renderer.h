#pragma once
// Offscreen rasteriser (OSMesa, headless): colour, metric depth, instance-id and surface-id
// images of textured triangle meshes seen by a pinhole camera. Shared by the synthetic-sequence
// generator, the augmentation of real sequences and the surfel map snapshots.
#include <cstddef>
#include <memory>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/render/mesh.h"
#include "slam/render/render_options.h"

namespace tessera::render {

/// The four images of one frame, all of the intrinsics' size, row 0 at the top. Every buffer is 0
/// where no geometry is drawn.
struct RenderOutput {
  /// CV_8UC3 colour in OpenCV's BGR order (cv::imwrite writes it correctly).
  cv::Mat rgb;
  /// CV_32F depth in metres: the camera-frame z of the visible surface at the pixel centre
  /// (along the optical axis, not along the ray, not a z-buffer value).
  cv::Mat depth;
  /// CV_16U MeshInstance::instance_id of the visible surface.
  cv::Mat instance;
  /// CV_16U Mesh::surface_ids of the visible triangle (0 also for non-planar geometry).
  cv::Mat surface;
};

/// Owns one OSMesa context and the GPU copies of the meshes it has drawn.
///
/// Create once and render many frames of any size. Not thread-safe: use one Renderer per thread
/// (each has its own context; several may live on one thread). Output is deterministic: the same
/// scene, pose, intrinsics and options give bit-identical images on every call.
///
/// GPU cache: each Mesh is uploaded on first use and kept, keyed by its address and checked
/// against a weak_ptr, so a Mesh that was destroyed (even if a new one reuses its address) is
/// re-uploaded, and entries of destroyed meshes are freed on the next render().
class Renderer {
 public:
  /// Creates the context (6-15 ms: context plus shader compilation, so create one per
  /// generator, not per frame). Throws core::ComputeError if OSMesa or the shaders are
  /// unavailable. A moved-from Renderer may only be assigned to or destroyed.
  Renderer();
  ~Renderer();
  Renderer(Renderer&&) noexcept;
  Renderer& operator=(Renderer&&) noexcept;
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  /// Draws `instances` (in order; exactly coincident surfaces resolve to the first drawn) seen by
  /// a camera with camera-to-world pose `T_world_camera` and `intrinsics`. Throws
  /// core::ParameterError on invalid intrinsics, options, poses or meshes (null, inconsistent),
  /// core::ComputeError on a GL failure.
  RenderOutput render(const std::vector<MeshInstance>& instances, const core::SE3& T_world_camera,
                      const core::Intrinsics& intrinsics, const RenderOptions& options = {});

  /// As render(), writing into `output` and reusing its buffers when they already have the
  /// right size and type (no allocation per frame in a sequence generator).
  void renderInto(const std::vector<MeshInstance>& instances, const core::SE3& T_world_camera,
                  const core::Intrinsics& intrinsics, const RenderOptions& options,
                  RenderOutput& output);

  /// GL renderer and version, e.g. "llvmpipe (LLVM 15.0.6, 256 bits), OpenGL 4.5 (Core
  /// Profile) Mesa 22.3.6", for logs and reports.
  std::string description() const;
  /// Number of meshes currently held on the GPU.
  std::size_t cachedMeshCount() const;
  /// Frees every cached mesh (they are re-uploaded on next use).
  void clearCache();

 private:
  struct Impl;
  /// The state; throws core::ComputeError on a moved-from Renderer instead of crashing.
  Impl& impl() const;

  std::unique_ptr<Impl> impl_;
};

}  // namespace tessera::render
