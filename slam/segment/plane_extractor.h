#pragma once
// Plane extraction from one depth image by agglomerative hierarchical clustering of the
// organized point cloud (after PEAC: Feng, Taguchi, Kamat, ICRA 2014):
//   1. blocks of block_size^2 px are fitted; blocks with missing depth, a depth discontinuity or
//      a high MSE are rejected (block_grid.h);
//   2. accepted blocks form a 4-connected graph; the adjacent pair with the smallest merged MSE is
//      merged while that MSE stays below T_mse(z) and the normals agree where they are
//      determined (block_merging.h);
//   3. regions with at least min_plane_pixels become planes; their boundaries are refined at
//      pixel level; pieces of one plane split by an occluder are joined (occluded_planes.h);
//      the planes are re-fitted on the refined pixels (plane_refinement.h);
//   4. planes whose residual is a curved bulge (a person, a bin) are dropped (plane_flatness.h).
//
//   const segment::PlaneExtraction r = segment::extractPlanes(depth, K);
//   r.planes[r.labels.at<int>(v, u)]  // when the label is >= 0
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/segment/block_grid.h"
#include "slam/segment/block_merging.h"
#include "slam/segment/crease_borders.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane.h"
#include "slam/segment/plane_fragments.h"
#include "slam/segment/plane_growing.h"
#include "slam/segment/plane_refinement.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// Wall-clock milliseconds of the plane sub-stages.
struct PlaneTimings {
  double cloud_ms = 0;   ///< back-projection
  double blocks_ms = 0;  ///< block fits and rejection
  double merge_ms = 0;   ///< agglomerative clustering
  double refine_ms = 0;  ///< pixel-level refinement and final re-fit
  double total_ms = 0;
};

struct PlaneExtraction {
  /// Largest first.
  std::vector<Plane> planes;
  /// CV_32SC1, same size as the depth: index into `planes`, or -1 for pixels on no plane
  /// (invalid depth, or valid but non-planar).
  cv::Mat labels;
  int valid_pixels = 0;     ///< pixels with valid depth
  int planar_pixels = 0;    ///< pixels with a plane label
  int blocks = 0;           ///< blocks in the grid
  int accepted_blocks = 0;  ///< blocks that passed the initial tests
  int merges = 0;           ///< merges of the clustering
  PlaneTimings timings;

  /// planar_pixels / valid_pixels, 0 when there is no valid pixel.
  double coverage() const;
  /// One line: "N planes, X % of valid pixels, t ms (cloud ..., blocks ..., merge ..., refine
  /// ...)".
  std::string summary() const;
};

/// The extractor as an object that keeps its working buffers (blocks, merge heap, refinement
/// and growth scratch) across frames: a per-frame pipeline then allocates nothing large, which
/// on this machine saves more time in page faults than some of the stages take.
class PlaneExtractor {
 public:
  /// Throws core::ParameterError for invalid options.
  explicit PlaneExtractor(const SegmentOptions& options = {});
  /// Extracts the planes of `cloud` into `out`; out.labels is reused when its size is unchanged
  /// (pass the same `out` every frame). out.timings.cloud_ms is left at 0.
  void extract(const OrganizedCloud& cloud, PlaneExtraction& out);
  const SegmentOptions& options() const { return options_; }

 private:
  SegmentOptions options_;
  BlockGrid grid_;
  MergeScratch merge_;
  RefinedLabels refined_;
  GrowthScratch growth_;
  CreaseSweepScratch creases_;
  FragmentScratch fragments_;
};

/// From a depth image (CV_32FC1, metres, 0/NaN/inf = invalid). Throws core::ParameterError for a
/// wrong type, a size that disagrees with the intrinsics, or invalid options.
PlaneExtraction extractPlanes(const cv::Mat& depth, const core::Intrinsics& K,
                              const SegmentOptions& options = {});

/// From an already back-projected cloud (segmentFrame() shares it with the later stages).
PlaneExtraction extractPlanes(const OrganizedCloud& cloud, const SegmentOptions& options = {});

}  // namespace tessera::segment
