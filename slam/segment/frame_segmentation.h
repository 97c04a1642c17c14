#pragma once
// Stage 1 of the pipeline: the hierarchical representation of one RGB-D frame (METHOD.md):
// planes, super-pixels over the rest, the per-pixel segment index i(p) and the region graphs.
//
//   const segment::FrameSegmentation s = segment::segmentFrame(rgb, depth, K);
//   const int i = s.segment_labels.at<int>(v, u);   // -1: no valid depth
//   if (s.isPlane(i)) s.planes[i]; else s.superpixels[s.superpixelIndex(i)];
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/segment/plane.h"
#include "slam/segment/plane_extractor.h"
#include "slam/segment/region_graph.h"
#include "slam/segment/segment_options.h"
#include "slam/segment/superpixels.h"

namespace tessera::segment {

/// Wall-clock milliseconds per step.
struct SegmentTimings {
  PlaneTimings planes;  ///< including back-projection (planes.cloud_ms)
  double superpixels_ms = 0;
  double graphs_ms = 0;  ///< both graphs and the segment label image
  double total_ms = 0;
};

struct FrameSegmentation {
  /// P planes, largest first.
  std::vector<Plane> planes;
  /// S super-pixels over the valid pixels on no plane.
  std::vector<Superpixel> superpixels;
  /// i(p), CV_32SC1: 0..P-1 = plane i, P..P+S-1 = super-pixel i-P, -1 = no valid depth. Every
  /// valid pixel has exactly one segment (0-based; METHOD.md's [1, P+S] is this plus one).
  cv::Mat segment_labels;
  /// E_p over plane indices 0..P-1.
  RegionGraph plane_graph;
  /// E_np over super-pixel indices 0..S-1 (not segment indices).
  RegionGraph superpixel_graph;
  int valid_pixels = 0;
  int planar_pixels = 0;
  SegmentTimings timings;

  int numSegments() const { return static_cast<int>(planes.size() + superpixels.size()); }
  bool isPlane(int segment) const {
    return segment >= 0 && segment < static_cast<int>(planes.size());
  }
  int superpixelIndex(int segment) const { return segment - static_cast<int>(planes.size()); }
  /// planar_pixels / valid_pixels (0 without valid pixels).
  double planarShare() const;
  /// Printable multi-line report: counts, shares, graph sizes, timings.
  std::string summary() const;
};

/// Segments one frame. Every call allocates its working buffers afresh (~15 MB at VGA); a
/// per-frame pipeline keeps a FrameSegmenter (frame_segmenter.h) instead, which reuses them. `bgr` is CV_8UC3 (OpenCV's BGR order, as datasets::TumFrame) or empty
/// (depth-only super-pixels); `depth` CV_32FC1 in metres with 0/NaN/inf = invalid. Throws
/// core::ParameterError on wrong types, sizes that disagree with each other or the intrinsics,
/// or invalid options.
FrameSegmentation segmentFrame(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
                               const SegmentOptions& options = {});

}  // namespace tessera::segment
