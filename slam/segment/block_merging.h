#pragma once
// PEAC's agglomerative hierarchical clustering of the block graph: repeatedly merge the pair of
// adjacent regions whose union has the smallest plane-fit MSE, as long as that MSE is below the
// depth-dependent threshold and the two normals agree. Regions with enough pixels are planes.
#include <cstdint>
#include <vector>

#include "slam/segment/block_grid.h"
#include "slam/segment/plane_moments.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

struct BlockClustering {
  /// Per block (row-major, as BlockGrid): index into `regions`, or -1 (rejected block, or a
  /// region below the minimum support).
  std::vector<int> block_region;
  /// Moments of the regions with at least `min_pixels` points, largest first (ties: smallest
  /// block index first), so the numbering is deterministic.
  std::vector<PlaneMoments> regions;
  int initial_nodes = 0;  ///< accepted blocks
  int initial_edges = 0;  ///< block-graph edges that passed the init angle test
  int merges = 0;         ///< merges performed
};

/// A candidate merge of the regions containing blocks a and b, keyed by the MSE of their union
/// when it was queued (m^2).
struct MergeCandidate {
  float mse;
  int a, b;
};

/// Buffers of clusterBlocks, kept by a caller that runs it every frame.
struct MergeScratch {
  std::vector<PlaneMoments> moments;  ///< per root: moments of the region
  std::vector<double> sse;            ///< per root: n * plane-fit MSE of the region, m^2
  std::vector<core::Vec3> normals;    ///< per root: plane normal, toward the camera
  std::vector<std::uint8_t> stale;    ///< per root: normal needs a re-fit
  std::vector<int> parent;            ///< union-find over blocks
  std::vector<MergeCandidate> heap;
};

BlockClustering clusterBlocks(const BlockGrid& grid, int min_pixels, const SegmentOptions& o,
                              MergeScratch* scratch = nullptr);

/// The merge test of two regions (moments, sse = n x the region's own plane-fit MSE, plane
/// normal): the normals agree within acos(merge_cos) unless one of them is not determined
/// (SegmentOptions::merge_angle_min_conditioning), the union's MSE (returned in `mse`) is below
/// T_mse at the union's depth, and the residual the union adds is explained by noise plus a
/// nearly flat surface (SegmentOptions::merge_excess_*; regions below `excess_min_pixels` are
/// left to T_mse). The agglomeration's test, also used to join occluded pieces of a plane.
bool mergeAcceptable(const PlaneMoments& ma, double sse_a, const core::Vec3& na,
                     const PlaneMoments& mb, double sse_b, const core::Vec3& nb,
                     const SegmentOptions& o, double merge_cos, double excess_min_pixels,
                     double& mse);

/// Whether a region's normal is determined: its smaller in-plane variance is at least
/// SegmentOptions::merge_angle_min_conditioning times its plane-fit MSE (sse / n).
bool normalDetermined(const PlaneMoments& m, double sse, const SegmentOptions& o);

/// The middle eigenvalue of the points' covariance (the smaller in-plane variance), given the
/// smallest `lambda` (the plane-fit MSE), m^2.
double smallerInPlaneVariance(const PlaneMoments& m, double lambda);

}  // namespace tessera::segment
