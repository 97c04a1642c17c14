#include "slam/segment/segmentation_overlay.h"

#include <fmt/format.h>

#include <algorithm>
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

cv::Vec3b groupColor(int g) {
  // BGR; chosen to stay distinct from each other over a warehouse's greys and browns.
  static const cv::Vec3b kPalette[] = {
      {200, 130, 40}, {40, 40, 230}, {0, 210, 255},  {60, 200, 60},   {220, 60, 220},
      {0, 140, 255},  {230, 220, 0}, {120, 60, 180}, {150, 250, 150}, {80, 80, 150}};
  constexpr int n = sizeof(kPalette) / sizeof(kPalette[0]);
  if (g < 0) return {128, 128, 128};
  return g < n ? kPalette[g] : planeColor(g + 7);
}

namespace {

void drawLabel(cv::Mat& out, const std::string& text, cv::Point at, double scale,
               const cv::Scalar& color = cv::Scalar(255, 255, 255)) {
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, 2, &baseline);
  const cv::Point org(at.x - ts.width / 2, at.y + ts.height / 2);
  cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
  cv::putText(out, text, org, cv::FONT_HERSHEY_SIMPLEX, scale, color, 2, cv::LINE_AA);
}

void drawCaption(cv::Mat& out, const std::string& caption) {
  const double cs = std::max(0.35, out.cols / 1400.0);
  int baseline = 0;
  const cv::Size ts = cv::getTextSize(caption, cv::FONT_HERSHEY_SIMPLEX, cs, 1, &baseline);
  cv::Mat band = out(cv::Rect(0, 0, std::min(out.cols, ts.width + 10),
                              std::min(out.rows, ts.height + baseline + 8)));
  band *= 0.25;  // translucent dark band: the image stays visible under the text
  cv::putText(out, caption, cv::Point(5, ts.height + 4), cv::FONT_HERSHEY_SIMPLEX, cs,
              cv::Scalar(255, 255, 255), 1, cv::LINE_AA);
}

// Fills regions (label a -> colour of a, via colorOf) over `out`, outlines them, draws
// super-pixel borders and darkens pixels without depth. `regionOf` maps a segment to a region
// (-1 = none): planes are regions, super-pixels are not.
template <typename ColorOf>
void paintPlanes(cv::Mat& out, const cv::Mat& seg, int P, ColorOf colorOf, double alpha,
                 bool superpixel_borders) {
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
        // Planes: colour over the image, outline in the darker colour.
        const cv::Vec3b c = colorOf(a);
        o[u] = border ? cv::Vec3b(c[0] * 0.5, c[1] * 0.5, c[2] * 0.5)
                      : o[u] * (1.0 - alpha) + c * alpha;
      } else if (border && superpixel_borders) {
        // Super-pixel borders in light grey; a border against a plane is left to its outline.
        const bool against_plane = (u > 0 && l[u - 1] >= 0 && l[u - 1] < P) ||
                                   (u + 1 < seg.cols && l[u + 1] >= 0 && l[u + 1] < P) ||
                                   (up && up[u] >= 0 && up[u] < P) ||
                                   (down && down[u] >= 0 && down[u] < P);
        if (!against_plane) o[u] = o[u] * 0.3 + cv::Vec3b(245, 245, 245) * 0.7;
      } else if (!superpixel_borders) {
        o[u] = o[u] * 0.6;  // non-planar pixels recede in the group panel
      }
    }
  }
}

// The pixel deepest inside each plane's mask (a centroid can fall outside an L-shaped or holed
// region): where its label goes.
std::vector<cv::Point> labelPoints(const cv::Mat& seg, int P) {
  std::vector<cv::Point> at(P);
  cv::Mat mask, dist;
  for (int i = 0; i < P; ++i) {
    cv::compare(seg, i, mask, cv::CMP_EQ);
    cv::distanceTransform(mask, dist, cv::DIST_L2, 3);
    cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at[i]);
  }
  return at;
}

}  // namespace

cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s) {
  return renderSegmentationOverlay(bgr, s, OverlayOptions{});
}

cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s,
                                  const OverlayOptions& options) {
  const cv::Mat& seg = s.segment_labels;
  if (!bgr.empty() && (bgr.type() != CV_8UC3 || bgr.size() != seg.size())) {
    throw core::ParameterError("segment: overlay needs a CV_8UC3 image of the segmentation's size");
  }
  const int P = static_cast<int>(s.planes.size());
  if ((!options.plane_ids.empty() && static_cast<int>(options.plane_ids.size()) != P) ||
      (!options.plane_groups.empty() && static_cast<int>(options.plane_groups.size()) != P)) {
    throw core::ParameterError("segment: overlay needs one id and one group per plane");
  }
  const cv::Mat base = bgr.empty() ? cv::Mat(seg.size(), CV_8UC3, cv::Scalar(128, 128, 128)) : bgr;
  cv::Mat out = base.clone();
  std::vector<cv::Vec3b> colors(P);
  for (int i = 0; i < P; ++i) {
    colors[i] = planeColor(options.plane_ids.empty() ? i : options.plane_ids[i]);
  }
  paintPlanes(
      out, seg, P, [&](int a) { return colors[a]; }, 0.55, true);
  const std::vector<cv::Point> at = labelPoints(seg, P);
  const double scale = std::max(0.4, seg.cols / 1100.0);
  for (int i = 0; i < P; ++i) {
    drawLabel(out, std::to_string(options.plane_ids.empty() ? i : options.plane_ids[i]), at[i],
              scale);
  }
  drawCaption(out, fmt::format("{} planes ({:.0f}% of valid px), {} super-pixels, {:.1f} ms", P,
                               100.0 * s.planarShare(), s.superpixels.size(), s.timings.total_ms));
  if (options.plane_groups.empty()) return out;

  // Second panel: planes in the colour of their group, merge scores on the plane graph.
  cv::Mat groups = base.clone();
  paintPlanes(
      groups, seg, P, [&](int a) { return groupColor(options.plane_groups[a]); }, 0.65, false);
  for (const OverlayOptions::Edge& e : options.edges) {
    if (e.a < 0 || e.b < 0 || e.a >= P || e.b >= P) continue;
    const double b = std::clamp(e.value, 0.0, 1.0);
    const cv::Scalar c(40, 255 * b, 255 * (1.0 - b));
    cv::line(groups, at[e.a], at[e.b], cv::Scalar(0, 0, 0), 4, cv::LINE_AA);
    cv::line(groups, at[e.a], at[e.b], c, 2, cv::LINE_AA);
  }
  // Group labels on each group's largest plane (planes are numbered largest first).
  std::vector<bool> labelled;
  for (int i = 0; i < P; ++i) {
    const int g = options.plane_groups[i];
    if (g < 0) continue;
    if (g >= static_cast<int>(labelled.size())) labelled.resize(g + 1, false);
    if (labelled[g]) continue;
    labelled[g] = true;
    const std::string text = g < static_cast<int>(options.group_labels.size())
                                 ? options.group_labels[g]
                                 : fmt::format("B{}", g);
    drawLabel(groups, text, at[i], scale);
  }
  if (!options.group_caption.empty()) drawCaption(groups, options.group_caption);
  cv::Mat both;
  cv::hconcat(out, groups, both);
  return both;
}

}  // namespace tessera::segment
