#pragma once
// Stage 1 as an object that a per-frame pipeline keeps: the same computation as
// segmentFrame(), with every working buffer (cloud, blocks, merge heap, refinement, growth,
// super-pixels, graphs) kept across frames. Pass the same FrameSegmentation every frame and its
// label image is reused too; a steady-state call then makes no large allocation. On this
// machine fresh multi-megabyte buffers cost 2-5 ms per frame in page faults.
//
//   segment::FrameSegmenter segmenter(options);
//   segment::FrameSegmentation s;
//   for (...) segmenter.segment(rgb, depth, K, s);
#include <opencv2/core.hpp>

#include "slam/core/intrinsics.h"
#include "slam/segment/frame_segmentation.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_extractor.h"
#include "slam/segment/region_graph.h"
#include "slam/segment/segment_options.h"
#include "slam/segment/superpixels.h"

namespace tessera::segment {

class FrameSegmenter {
 public:
  /// Throws core::ParameterError for invalid options.
  explicit FrameSegmenter(const SegmentOptions& options = {});

  /// See segmentFrame() for the arguments and errors; the result goes to `out`.
  void segment(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
               FrameSegmentation& out);
  FrameSegmentation segment(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K);

  const SegmentOptions& options() const { return options_; }

 private:
  SegmentOptions options_;
  OrganizedCloud cloud_;
  PlaneExtractor planes_;
  PlaneExtraction plane_result_;
  SuperpixelScratch superpixel_scratch_;
  SuperpixelSegmentation superpixel_result_;
  GraphScratch plane_graph_scratch_, superpixel_graph_scratch_;
};

}  // namespace tessera::segment
