#include "slam/system/frame_labels.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "slam/core/error.h"

namespace tessera::system {

cv::Mat labelsFromGamma(const segment::FrameSegmentation& seg, const std::vector<double>& gamma,
                        double static_threshold, const std::vector<int>& plane_track) {
  const int segments = seg.numSegments();
  if (static_cast<int>(gamma.size()) != segments) {
    throw core::ParameterError("labelsFromGamma: " + std::to_string(gamma.size()) +
                               " gamma values for " + std::to_string(segments) + " segments");
  }
  if (plane_track.size() != seg.planes.size()) {
    throw core::ParameterError("labelsFromGamma: plane_track has " +
                               std::to_string(plane_track.size()) + " entries for " +
                               std::to_string(seg.planes.size()) + " planes");
  }
  std::vector<std::uint16_t> value(segments);
  for (int i = 0; i < segments; ++i) {
    if (gamma[i] >= static_threshold) {
      value[i] = kLabelStatic;
    } else if (seg.isPlane(i) && plane_track[i] > 0) {
      value[i] = static_cast<std::uint16_t>(std::min(plane_track[i], 65533));
    } else {
      value[i] = kLabelDynamicNonPlanar;
    }
  }
  const cv::Mat& s = seg.segment_labels;
  cv::Mat out(s.size(), CV_16UC1);
  for (int v = 0; v < s.rows; ++v) {
    const int* in = s.ptr<int>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < s.cols; ++u) {
      const int i = in[u];
      o[u] = (i >= 0 && i < segments) ? value[i] : kLabelNoDepth;
    }
  }
  return out;
}

cv::Mat staticLabels(const cv::Mat& depth) {
  if (depth.type() != CV_32FC1) throw core::ParameterError("staticLabels: depth must be CV_32FC1");
  cv::Mat out(depth.size(), CV_16UC1);
  for (int v = 0; v < depth.rows; ++v) {
    const float* d = depth.ptr<float>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < depth.cols; ++u) {
      o[u] = (std::isfinite(d[u]) && d[u] > 0.f) ? kLabelStatic : kLabelNoDepth;
    }
  }
  return out;
}

cv::Mat repeatedLabels(const cv::Mat& previous, const cv::Mat& depth) {
  cv::Mat out = staticLabels(depth);
  if (previous.type() != CV_16UC1 || previous.size() != depth.size()) return out;
  for (int v = 0; v < out.rows; ++v) {
    const std::uint16_t* p = previous.ptr<std::uint16_t>(v);
    std::uint16_t* o = out.ptr<std::uint16_t>(v);
    for (int u = 0; u < out.cols; ++u) {
      if (o[u] != kLabelNoDepth && p[u] != kLabelNoDepth) o[u] = p[u];
    }
  }
  return out;
}

}  // namespace tessera::system
