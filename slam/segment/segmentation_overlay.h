#pragma once
// A picture of a FrameSegmentation for people: planes in distinct colours blended over the
// image with their outlines and ids, super-pixel borders over the non-planar area, pixels
// without depth darkened, and a one-line caption.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/segment/frame_segmentation.h"

namespace tessera::segment {

/// Colour (BGR) of plane i: hues spaced by the golden angle, so neighbours in the numbering
/// (similar sizes, often adjacent) get clearly different colours.
cv::Vec3b planeColor(int i);

/// Colour (BGR) of group (rigid body) g: a fixed palette of clearly distinct colours, group 0
/// (by convention the body of the largest plane, usually the background) a calm blue.
cv::Vec3b groupColor(int g);

/// `bgr` CV_8UC3 of the segmentation's size, or empty (a grey background is used). Returns a new
/// CV_8UC3 image.
cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s);

/// What a caller that knows more than stage 1 (persistent plane ids, rigid bodies) adds.
struct OverlayOptions {
  /// Per plane: the id drawn and the colour chosen by (planeColor(id)), e.g. persistent ids over
  /// a sequence, so that a plane keeps its colour from frame to frame. Empty: the plane index.
  std::vector<int> plane_ids;
  /// Per plane: a group (rigid body) index, -1 = none. Non-empty: a second panel to the right
  /// shows the groups in groupColor(g), so the output is twice as wide.
  std::vector<int> plane_groups;
  /// Per group: a short label drawn on its largest plane (e.g. "B1 2.1cm"); may be empty.
  std::vector<std::string> group_labels;
  /// Edges drawn in the group panel between the planes' label points, coloured from red (0) to
  /// green (1) by `value` (e.g. merge scores b_ij).
  struct Edge {
    int a = 0, b = 0;
    double value = 0;
  };
  std::vector<Edge> edges;
  /// Caption of the group panel.
  std::string group_caption;
};
cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s,
                                  const OverlayOptions& options);

}  // namespace tessera::segment
