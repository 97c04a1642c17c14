#include "slam/system/repeated_frame.h"

#include <cstring>

namespace tessera::system {

bool sameImage(const cv::Mat& a, const cv::Mat& b) {
  if (a.empty() || b.empty() || a.size() != b.size() || a.type() != b.type()) return false;
  const std::size_t row_bytes = static_cast<std::size_t>(a.cols) * a.elemSize();
  for (int v = 0; v < a.rows; ++v) {
    if (std::memcmp(a.ptr(v), b.ptr(v), row_bytes) != 0) return false;
  }
  return true;
}

const char* repeatName(Repeat r) {
  switch (r) {
    case Repeat::kColour:
      return "colour";
    case Repeat::kDepth:
      return "depth";
    case Repeat::kBoth:
      return "colour+depth";
    case Repeat::kNone:
      break;
  }
  return "";
}

Repeat RepeatedFrameDetector::next(const cv::Mat& bgr, const cv::Mat& depth) {
  const bool colour = sameImage(bgr, last_bgr_);
  const bool same_depth = sameImage(depth, last_depth_);
  bgr.copyTo(last_bgr_);
  depth.copyTo(last_depth_);
  if (colour && same_depth) return Repeat::kBoth;
  if (colour) return Repeat::kColour;
  return same_depth ? Repeat::kDepth : Repeat::kNone;
}

}  // namespace tessera::system
