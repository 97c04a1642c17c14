#pragma once
// A picture of a FrameSegmentation for people: planes in distinct colours blended over the
// image with their outlines and ids, super-pixel borders over the non-planar area, pixels
// without depth darkened, and a one-line caption.
#include <opencv2/core.hpp>

#include "slam/segment/frame_segmentation.h"

namespace tessera::segment {

/// Colour (BGR) of plane i: hues spaced by the golden angle, so neighbours in the numbering
/// (similar sizes, often adjacent) get clearly different colours.
cv::Vec3b planeColor(int i);

/// `bgr` CV_8UC3 of the segmentation's size, or empty (a grey background is used). Returns a new
/// CV_8UC3 image.
cv::Mat renderSegmentationOverlay(const cv::Mat& bgr, const FrameSegmentation& s);

}  // namespace tessera::segment
