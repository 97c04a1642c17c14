#pragma once
// Pixel-level boundary refinement after block merging (PEAC's last step): blocks only follow
// plane boundaries to within a block, so the boundary blocks of every plane are eroded and
// their pixels, together with the valid pixels of adjacent rejected blocks, are re-assigned one
// by one to the nearest adjacent plane when close enough and normal-consistent. Planes are then
// re-fitted on the refined pixels.
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/segment/block_grid.h"
#include "slam/segment/block_merging.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// A region's plane as used for pixel tests: unit normal toward the camera and offset, m.
struct RegionPlane {
  float nx, ny, nz, d;
  float distance(const cv::Vec3f& x) const {
    return std::abs(nx * x[0] + ny * x[1] + nz * x[2] + d);
  }
};

struct RefinedLabels {
  /// CV_32SC1: region index of the clustering, -1 = none.
  cv::Mat labels;
  /// Moments of every region's refined pixels: the interior blocks' moments (already known) plus
  /// the re-assigned pixels, so the final re-fit never rescans the image.
  std::vector<PlaneMoments> moments;
  /// Per block: 1 if a plane block is in its 3x3 block neighbourhood (its pixels were candidates
  /// for refinement), else 0.
  std::vector<std::uint8_t> near_plane;
  /// The regions' planes fitted on their blocks (the refinement's reference planes).
  std::vector<RegionPlane> planes;
};

RefinedLabels refinePlaneLabels(const OrganizedCloud& cloud, const BlockGrid& grid,
                                const BlockClustering& clustering, const SegmentOptions& o);
/// The same into `out`, reusing its buffers.
void refinePlaneLabels(const OrganizedCloud& cloud, const BlockGrid& grid,
                       const BlockClustering& clustering, const SegmentOptions& o,
                       RefinedLabels& out);

/// Fits one plane per region on its refined pixels, drops regions with fewer than min_pixels
/// pixels, renumbers the rest by size (largest first; ties by old index) and rewrites
/// `refined.labels` in place accordingly.
std::vector<Plane> finalizePlanes(RefinedLabels& refined, int min_pixels, bool parallel);

/// labels (CV_32SC1) >= 0 become remap[label] (-1 drops the pixel from the planes); row-parallel.
void remapPlaneLabels(cv::Mat& labels, const std::vector<int>& remap, bool parallel);

/// How two candidate planes meet (SegmentOptions::refine_crease_min_angle_deg): kNone when
/// their normals are within acos(max_cos) of each other or the centroids (each region's, m) say
/// occlusion; concave when each centroid is on the camera's side of the other's plane, convex
/// when both are behind.
enum class Crease : std::uint8_t { kNone, kConcave, kConvex };
Crease creaseBetween(const RegionPlane& a, const RegionPlane& b, const cv::Vec3f& centroid_a,
                     const cv::Vec3f& centroid_b, float max_cos);

/// Which of the two planes of a crease the pixel with measured point x shows: 0 = a, 1 = b,
/// -1 = undecided (no crease, or a plane not facing the ray). Decided by the ray, not by the
/// noisy depth: a concave crease shows the plane the ray meets first, a convex one the plane it
/// meets last.
int visibleAtCrease(const RegionPlane& a, const RegionPlane& b, Crease kind, const cv::Vec3f& x);

/// The surface tangents at a pixel along its image row and column: central differences r px
/// apart, r = px_per_metre * z clamped to [1, 16]. A pixel is consistent with a plane when each
/// available tangent is within the refinement angle of the plane: no square root, no normalised
/// cross product, and a tangent across a depth jump or an invalid pixel is simply not used.
/// Parameters of LocalTangents, converted once per frame.
struct TangentStencil {
  float px_per_metre;  ///< stencil half-width per metre of depth, px
  float alpha, beta;   ///< depth-discontinuity threshold alpha z + beta per neighbour step
  static TangentStencil from(const SegmentOptions& o, int width);
};

struct LocalTangents {
  cv::Vec3f tu, tv;        ///< X(u + r, v) - X(u - r, v) and X(u, v + r) - X(u, v - r), m
  float tu2 = 0, tv2 = 0;  ///< their squared lengths
  bool has_u = false, has_v = false;

  /// Returns false when neither tangent is available (then every plane is consistent).
  bool compute(const OrganizedCloud& cloud, int u, int v, const TangentStencil& s);
  /// |n . t| <= sin(max angle) |t| for each available tangent (n unit).
  bool consistentWith(float nx, float ny, float nz, float sin2_max) const;
};

/// The pixel tests of the refinement, converted once per frame and shared by the refinement,
/// region growing (plane_growing.h) and the crease sweep (crease_borders.h): a pixel is near a
/// plane within refine_sigma z^2 + refine_eps, and its tangents agree with the plane within
/// refine_max_angle_deg.
struct PixelPlaneTests {
  float sigma, eps;  ///< the distance tolerance sigma z^2 + eps, m
  float sin2_max;    ///< sin^2 of refine_max_angle_deg
  float crease_cos;  ///< cos of refine_crease_min_angle_deg (creaseBetween's max_cos)
  TangentStencil stencil;
  static PixelPlaneTests from(const SegmentOptions& o, int width);

  float tolerance(float z) const { return sigma * z * z + eps; }
  bool near(const RegionPlane& pl, const cv::Vec3f& x) const {
    return pl.distance(x) < tolerance(x[2]);
  }
  bool agrees(const LocalTangents& t, const RegionPlane& pl) const {
    return t.consistentWith(pl.nx, pl.ny, pl.nz, sin2_max);
  }
};

}  // namespace tessera::segment
