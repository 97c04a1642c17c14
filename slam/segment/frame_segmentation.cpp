#include "slam/segment/frame_segmentation.h"

#include <fmt/format.h>

#include "slam/segment/frame_segmenter.h"

namespace tessera::segment {

double FrameSegmentation::planarShare() const {
  return valid_pixels > 0 ? static_cast<double>(planar_pixels) / valid_pixels : 0.0;
}

std::string FrameSegmentation::summary() const {
  const int sp_pixels = valid_pixels - planar_pixels;
  return fmt::format(
      "{} planes ({:.1f} % of {} valid pixels), {} super-pixels (mean {:.0f} px), {} plane edges, "
      "{} super-pixel edges\n"
      "time {:.2f} ms: planes {:.2f} (cloud {:.2f}, blocks {:.2f}, merge {:.2f}, refine {:.2f}), "
      "super-pixels {:.2f}, graphs {:.2f}",
      planes.size(), 100.0 * planarShare(), valid_pixels, superpixels.size(),
      superpixels.empty() ? 0.0 : static_cast<double>(sp_pixels) / superpixels.size(),
      plane_graph.edges.size(), superpixel_graph.edges.size(), timings.total_ms,
      timings.planes.total_ms, timings.planes.cloud_ms, timings.planes.blocks_ms,
      timings.planes.merge_ms, timings.planes.refine_ms, timings.superpixels_ms, timings.graphs_ms);
}

FrameSegmentation segmentFrame(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
                               const SegmentOptions& o) {
  return FrameSegmenter(o).segment(bgr, depth, K);
}

}  // namespace tessera::segment
