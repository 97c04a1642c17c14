#pragma once
// The borders of planes that meet at a crease, decided by the ray after growing
// (SegmentOptions::refine_crease_sweep). The refinement's candidates for a pixel are the planes
// of its 3x3 block neighbourhood, so where every block of one surface next to a crease was
// rejected (a room corner at 4 m: a block across the corner fails the MSE test, and the blocks
// beside it are disparity terraces), that surface is no candidate there, and the strip between
// the corner and its first accepted block goes to the other wall: within the distance tolerance
// (~7 cm at 4 m) and with tangents that straddle the corner. Region growing then stops at that
// strip, because the pixels are taken. This pass walks every border between two planes that
// meet at a crease (creaseBetween) and moves a pixel to the other plane when that plane's
// distance test passes and the pixel's ray shows that plane (visibleAtCrease), then continues
// from the moved pixel (a wavefront, bounded by the distance tolerance).
#include <vector>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_refinement.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// Buffers of sweepCreaseBorders, kept by a caller that runs it every frame.
struct CreaseSweepScratch {
  std::vector<int> queue;                     ///< pixel index and target region, interleaved
  std::vector<std::vector<int>> chunk_seeds;  ///< the seeds of each row chunk
};

/// Moves crease-border pixels of `refined` as described above, updating the labels and the
/// moments (the reference planes stay those of the refinement). The seeds are found in row
/// chunks (in parallel when SegmentOptions::parallel) and walked serially in raster order: the
/// same result for any thread count. Returns the number of pixels moved.
int sweepCreaseBorders(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o,
                       CreaseSweepScratch* scratch = nullptr);

}  // namespace tessera::segment
