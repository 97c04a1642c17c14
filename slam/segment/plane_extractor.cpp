#include "slam/segment/plane_extractor.h"

#include <fmt/format.h>

#include "slam/core/stopwatch.h"
#include "slam/segment/block_grid.h"
#include "slam/segment/block_merging.h"
#include "slam/segment/crease_borders.h"
#include "slam/segment/occluded_planes.h"
#include "slam/segment/plane_flatness.h"
#include "slam/segment/plane_fragments.h"
#include "slam/segment/plane_growing.h"
#include "slam/segment/plane_refinement.h"

namespace tessera::segment {

double PlaneExtraction::coverage() const {
  return valid_pixels > 0 ? static_cast<double>(planar_pixels) / valid_pixels : 0.0;
}

std::string PlaneExtraction::summary() const {
  return fmt::format(
      "{} planes, {:.1f} % of valid pixels, {:.2f} ms (cloud {:.2f}, blocks {:.2f}, merge {:.2f}, "
      "refine {:.2f}); {} of {} blocks accepted, {} merges",
      planes.size(), 100.0 * coverage(), timings.total_ms, timings.cloud_ms, timings.blocks_ms,
      timings.merge_ms, timings.refine_ms, accepted_blocks, blocks, merges);
}

PlaneExtraction extractPlanes(const cv::Mat& depth, const core::Intrinsics& K,
                              const SegmentOptions& options) {
  options.validate();
  core::Stopwatch sw;
  const OrganizedCloud cloud = backProjectDepth(depth, K, options.parallel);
  const double cloud_ms = sw.lap();
  PlaneExtraction r = extractPlanes(cloud, options);
  r.timings.cloud_ms = cloud_ms;
  r.timings.total_ms += cloud_ms;
  return r;
}

PlaneExtraction extractPlanes(const OrganizedCloud& cloud, const SegmentOptions& o) {
  PlaneExtraction r;
  PlaneExtractor(o).extract(cloud, r);
  return r;
}

PlaneExtractor::PlaneExtractor(const SegmentOptions& options) : options_(options) {
  options_.validate();
}

void PlaneExtractor::extract(const OrganizedCloud& cloud, PlaneExtraction& r) {
  const SegmentOptions& o = options_;
  core::Stopwatch sw;
  const int w = cloud.width(), h = cloud.height();
  const int min_pixels = o.minPlanePixelsFor(w, h);
  r.planes.clear();
  r.timings = PlaneTimings{};
  r.valid_pixels = cloud.valid_pixels;
  r.planar_pixels = 0;

  initBlocks(cloud, o, grid_);
  r.blocks = grid_.cols * grid_.rows;
  r.timings.blocks_ms = sw.lap();

  const BlockClustering clustering = clusterBlocks(grid_, min_pixels, o, &merge_);
  r.accepted_blocks = clustering.initial_nodes;
  r.merges = clustering.merges;
  r.timings.merge_ms = sw.lap();

  // The refinement writes straight into the caller's label image (reused across frames when the
  // caller passes the same `r`), not into a buffer of ours that a later call would overwrite.
  refined_.labels = r.labels;
  refinePlaneLabels(cloud, grid_, clustering, o, refined_);
  growPlanes(cloud, refined_, o, &growth_);
  sweepCreaseBorders(cloud, refined_, o, &creases_);
  // Growth and speck absorption run one after the other: one per-pixel buffer serves both.
  fragments_.piece_of.swap(growth_.failed);
  absorbPlaneFragments(cloud, grid_, refined_, o.planeFragmentMaxPixelsFor(w, h), &fragments_);
  fragments_.piece_of.swap(growth_.failed);
  joinOccludedPlanes(cloud, o, refined_);
  r.planes = finalizePlanes(refined_, min_pixels, o.parallel);
  dropCurvedPlanes(cloud, o, r.planes, refined_.labels);
  r.labels = refined_.labels;
  refined_.labels.release();
  for (const Plane& p : r.planes) r.planar_pixels += p.pixels;
  r.timings.refine_ms = sw.lap();
  r.timings.total_ms = r.timings.blocks_ms + r.timings.merge_ms + r.timings.refine_ms;
}

}  // namespace tessera::segment
