#pragma once
// Triangle meshes and their placement in the world, as plain data for render::Renderer.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/se3.h"

namespace tessera::render {

/// A triangle mesh in its own (object) frame, metres. Immutable once handed to a Renderer: the
/// renderer caches its GPU copy keyed by the Mesh's address (see Renderer), so build a new Mesh
/// instead of editing one that was already rendered.
struct Mesh {
  /// Vertex positions in the object frame, metres.
  std::vector<Eigen::Vector3f> vertices;
  /// Optional per-vertex normals (same size as vertices, need not be unit length). Empty: the
  /// geometric normal of each triangle is used (flat shading).
  std::vector<Eigen::Vector3f> normals;
  /// Per-vertex texture coordinates (same size as vertices). Required when `texture` is set.
  /// u runs right along the image columns, v down along its rows; (0, 0) is the top-left corner
  /// of the image's first row and (1, 1) its bottom-right corner; the texture repeats outside.
  std::vector<Eigen::Vector2f> uvs;
  /// Vertex indices. The winding does not matter for visibility (no back-face culling) nor for
  /// shading (two-sided lighting); by convention the builders wind counter-clockwise seen from
  /// the side the normal points to.
  std::vector<std::array<std::uint32_t, 3>> triangles;
  /// Per-triangle surface id written to RenderOutput::surface: one id per planar face, 0 for
  /// non-planar geometry. Empty: every triangle gets 0.
  std::vector<std::uint16_t> surface_ids;
  /// Optional texture, CV_8UC3 in OpenCV's BGR order, sampled bilinearly with repeat.
  cv::Mat texture;
  /// Colour of an untextured mesh, BGR order (0..255). Ignored when `texture` is set.
  cv::Vec3b base_color_bgr{128, 128, 128};

  /// Throws core::ParameterError describing the first inconsistency (sizes, index range,
  /// non-finite vertices, texture type, texture without uvs).
  void validate() const;
};

/// One placement of a mesh in the scene. Several instances may share one Mesh (drawn once per
/// instance, uploaded once).
struct MeshInstance {
  /// The geometry; must not be null.
  std::shared_ptr<const Mesh> mesh;
  /// Object-to-world pose (maps object-frame points into the world frame).
  core::SE3 T_world_object;
  /// Written to RenderOutput::instance for every pixel this instance wins; 0 is the background
  /// value, so give drawn objects ids >= 1.
  std::uint16_t instance_id = 1;
};

}  // namespace tessera::render
