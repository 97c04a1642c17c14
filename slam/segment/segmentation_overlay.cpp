#include "slam/segment/segmentation_overlay.h"

#include <fmt/format.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <string>

#include "slam/core/error.h"

namespace tessera::segment {

cv::Vec3b planeColor(int i) {
  const double hue = std::fmod(i * 137.50776405, 360.0);  // golden angle
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue / 2.0, i % 2 ? 190 : 255, i % 3 == 2 ? 200 : 255));
  cv::Mat bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  return bgr.at<cv::Vec3b>(0, 0);
}

cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s) {
  const cv::Mat& seg = s.segment_labels;
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != seg.size())) {
    throw core::ParameterError("segment: overlay needs a CV_8UC3 image of the segmentation's size");
  }
  const int P = static_cast<int>(s.planes.size());
  cv::Mat out = bgr.empty() ? cv::Mat(seg.size(), CV_8UC3, cv::Scalar(128, 128, 128)) : bgr.clone();
  std::vector<cv::Vec3b> colors(P);
  for (int i = 0; i < P; ++i) colors[i] = planeColor(i);

  for (int v = 0; v < seg.rows; ++v) {
    const int* l = seg.ptr<int>(v);
    const int* up = v > 0 ? seg.ptr<int>(v - 1) : nullptr;
    const int* down = v + 1 < seg.rows ? seg.ptr<int>(v + 1) : nullptr;
    cv::Vec3b* o = out.ptr<cv::Vec3b>(v);
    for (int u = 0; u < seg.cols; ++u) {
      const int a = l[u];
      if (a < 0) {
        o[u] = o[u] * 0.35;  // no depth: darkened, still recognisable
        continue;
      }
      const bool border = (u > 0 && l[u - 1] != a) || (u + 1 < seg.cols && l[u + 1] != a) ||
                          (up && up[u] != a) || (down && down[u] != a);
      if (a < P) {
        // Planes: 55 % colour over the image, outline in the full colour, darker.
        const cv::Vec3b c = colors[a];
        o[u] = border ? cv::Vec3b(c[0] * 0.6, c[1] * 0.6, c[2] * 0.6) : o[u] * 0.45 + c * 0.55;
      } else if (border) {
        // Super-pixel borders in light grey; a border against a plane is left to its outline.
        const bool against_plane = (u > 0 && l[u - 1] >= 0 && l[u - 1] < P) ||
                                   (u + 1 < seg.cols && l[u + 1] >= 0 && l[u + 1] < P) ||
                                   (up && up[u] >= 0 && up[u] < P) ||
                                   (down && down[u] >= 0 && down[u] < P);
        if (!against_plane) o[u] = o[u] * 0.3 + cv::Vec3b(245, 245, 245) * 0.7;
      }
    }
  }

  // Plane ids at the pixel deepest inside each plane's mask (a centroid can fall outside an
  // L-shaped or holed region).
  const double scale = std::max(0.4, seg.cols / 1100.0);
  for (int i = 0; i < P; ++i) {
    cv::Mat mask = seg == i;
    cv::Mat dist;
    cv::distanceTransform(mask, dist, cv::DIST_L2, 3);
    cv::Point at;
    cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at);
    const std::string text = std::to_string(i);
    int baseline = 0;
    const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 2, &baseline);
    const cv::Point org(at.x - ts.width / 2, at.y + ts.height / 2);
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 4,
                cv::LINE_AA);
    cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(255, 255, 255), 2,
                cv::LINE_AA);
  }

  const std::string caption =
      fmt::format("{} planes ({:.0f}% of valid px), {} super-pixels, {:.1f} ms", P,
                  100.0 * s.planarShare(), s.superpixels.size(), s.timings.total_ms);
  const double cs = std::max(0.35, seg.cols / 1400.0);
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, cs, 1, &baseline);
  cv::rectangle(out, cv::Rect(0, 0, ts.width + 10, ts.height + baseline + 8), cv::Scalar(0, 0, 0),
                cv::FILLED);
  cv::putText(out, caption, cv::Point(5, ts.height + 4), cv::FONT_HERSHEY_SIMPLEX, cs,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
  return out;
}

}  // namespace tessera::segment
