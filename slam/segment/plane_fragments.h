#pragma once
// Clean-up after the pixel-level refinement: valid pixels that failed the refinement tests
// inside a plane (noise spikes, rims of depth dropouts) form small specks. Too small to be
// useful segments and almost always part of the surface around them, they join that plane
// instead of becoming hundreds of 1-20 px super-pixels.
#include <utility>
#include <vector>

#include "slam/segment/block_grid.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_refinement.h"

namespace tessera::segment {

/// Buffers of absorbPlaneFragments, kept by a caller that runs it every frame.
struct FragmentScratch {
  std::vector<int> piece_of;  ///< per pixel: 0 = not visited, else piece id
  std::vector<std::pair<int, int>> piece, stack;
};

/// Every 4-connected piece of valid, unlabelled pixels with at most `max_pixels` pixels whose
/// 4-neighbours are all labelled with one plane k (or invalid, or outside the image) is
/// labelled k, and its points are added to refined.moments[k]. Returns the pixels absorbed.
int absorbPlaneFragments(const OrganizedCloud& cloud, const BlockGrid& grid, RefinedLabels& refined,
                         int max_pixels, FragmentScratch* scratch = nullptr);

}  // namespace tessera::segment
