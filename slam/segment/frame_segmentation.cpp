#include "slam/segment/frame_segmentation.h"

#include <fmt/format.h>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/stopwatch.h"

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
  o.validate();
  Stopwatch total;
  Stopwatch sw;
  const OrganizedCloud cloud = backProjectDepth(depth, K, o.parallel);
  const double cloud_ms = sw.lap();
  PlaneExtraction pe = extractPlanes(cloud, o);
  pe.timings.cloud_ms = cloud_ms;
  pe.timings.total_ms += cloud_ms;
  sw.lap();

  FrameSegmentation s;
  SuperpixelSegmentation sp = computeSuperpixels(bgr, cloud, pe.labels, o);
  s.timings.superpixels_ms = sw.lap();

  // The two graphs and i(p) are independent: three tasks, each writing only its own output.
  const int P = static_cast<int>(pe.planes.size());
  s.segment_labels.create(depth.rows, depth.cols, CV_32SC1);
  auto task = [&](int t) {
    if (t == 0) {
      s.plane_graph = buildPlaneGraph(pe.labels, P, cloud, o);
    } else if (t == 1) {
      s.superpixel_graph =
          buildSuperpixelGraph(sp.labels, static_cast<int>(sp.superpixels.size()), cloud);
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

  s.planes = std::move(pe.planes);
  s.superpixels = std::move(sp.superpixels);
  s.valid_pixels = pe.valid_pixels;
  s.planar_pixels = pe.planar_pixels;
  s.timings.planes = pe.timings;
  s.timings.total_ms = total.lap();
  return s;
}

}  // namespace tessera::segment
