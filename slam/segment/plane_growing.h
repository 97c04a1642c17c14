#pragma once
// Region growing after the block-local refinement: a plane also claims valid unlabelled pixels
// connected to it beyond its 3x3 block neighbourhood when they pass the same distance and
// tangent tests. This recovers the parts of a surface that depth holes or clutter cut off from
// the plane's blocks (a box top split by two dropouts, a floor strip between chair legs), which
// block merging alone leaves to the super-pixels.
#include <vector>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_refinement.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// Buffers of growPlanes, kept by a caller that runs it every frame.
struct GrowthScratch {
  std::vector<int> failed;  ///< per pixel: the last plane it failed the tests for
  std::vector<int> queue;
};

/// Grows every labelled region of `refined` into 4-connected unlabelled valid pixels, breadth
/// first from the current boundaries (serial, raster-ordered seeds: deterministic), adding the
/// claimed pixels to the labels and moments. Returns the pixels claimed.
int growPlanes(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o,
               GrowthScratch* scratch = nullptr);

}  // namespace tessera::segment
