#include "slam/segment/frame_segmenter.h"

#include "slam/core/error.h"
#include "slam/core/stopwatch.h"

namespace tessera::segment {

FrameSegmenter::FrameSegmenter(const SegmentOptions& options)
    : options_(options), planes_(options) {}

FrameSegmentation FrameSegmenter::segment(const cv::Mat& bgr, const cv::Mat& depth,
                                          const core::Intrinsics& K) {
  FrameSegmentation s;
  segment(bgr, depth, K, s);
  return s;
}

void FrameSegmenter::segment(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
                             FrameSegmentation& s) {
  const SegmentOptions& o = options_;
  // The colour image is checked before any work, so that a bad call fails fast.
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != depth.size())) {
    throw core::ParameterError("segment: colour image must be CV_8UC3 of the depth's size (" +
                               std::to_string(depth.cols) + "x" + std::to_string(depth.rows) +
                               "), got " + std::to_string(bgr.cols) + "x" +
                               std::to_string(bgr.rows));
  }
  core::Stopwatch total;
  core::Stopwatch sw;
  backProjectDepth(depth, K, o.parallel, cloud_);
  const double cloud_ms = sw.lap();
  PlaneExtraction& pe = plane_result_;
  planes_.extract(cloud_, pe);
  pe.timings.cloud_ms = cloud_ms;
  pe.timings.total_ms += cloud_ms;
  sw.lap();

  SuperpixelSegmentation& sp = superpixel_result_;
  computeSuperpixels(bgr, cloud_, pe.labels, o, sp, superpixel_scratch_);
  s.timings = SegmentTimings{};
  s.timings.superpixels_ms = sw.lap();

  // The two graphs and i(p) are independent: three tasks, each writing only its own output.
  const int P = static_cast<int>(pe.planes.size());
  s.segment_labels.create(depth.rows, depth.cols, CV_32SC1);
  auto task = [&](int t) {
    if (t == 0) {
      s.plane_graph = buildPlaneGraph(pe.labels, P, cloud_, o, &plane_graph_scratch_);
    } else if (t == 1) {
      s.superpixel_graph = buildSuperpixelGraph(sp.labels, static_cast<int>(sp.superpixels.size()),
                                                cloud_, &superpixel_graph_scratch_);
    } else {
      // i(p): planes first, then super-pixels shifted by P.
      for (int v = 0; v < depth.rows; ++v) {
        const int* pl = pe.labels.ptr<int>(v);
        const int* sl = sp.labels.ptr<int>(v);
        int* out = s.segment_labels.ptr<int>(v);
        for (int u = 0; u < depth.cols; ++u) {
          out[u] = pl[u] >= 0 ? pl[u] : (sl[u] >= 0 ? sl[u] + P : -1);
        }
      }
    }
  };
  if (o.parallel) {
    cv::parallel_for_(cv::Range(0, 3), [&](const cv::Range& r) {
      for (int t = r.start; t < r.end; ++t) task(t);
    });
  } else {
    for (int t = 0; t < 3; ++t) task(t);
  }
  s.timings.graphs_ms = sw.lap();

  s.planes = pe.planes;
  s.superpixels = sp.superpixels;
  s.valid_pixels = pe.valid_pixels;
  s.planar_pixels = pe.planar_pixels;
  s.timings.planes = pe.timings;
  s.timings.total_ms = total.lap();
}

}  // namespace tessera::segment
