#pragma once
// Depth images as stored by RGB-D datasets: single-channel 16-bit PNG, one raw unit = 1/scale m
// (TUM: scale 5000, 7-Scenes: 1000), 0 = no measurement.
#include <opencv2/core.hpp>
#include <string>

namespace tessera::datasets {

/// Reads a depth image file as raw CV_16UC1. `where` prefixes error messages and should name the
/// file (for example "seq/depth/1.png: frame 3"). Throws core::InputError when the file is missing
/// or unreadable, cannot be decoded (corrupt or not an image), or is not 16-bit single-channel
/// ("depth image must be 16-bit"): an 8-bit depth would be a quantised or visualisation image, and
/// reading it as metres would give silently wrong geometry.
cv::Mat readRawDepth(const std::string& path, const std::string& where);

/// Reads a colour image (PNG, JPEG, anything OpenCV decodes) as CV_8UC3 in OpenCV's BGR channel
/// order. Grey images are expanded to three equal channels. Same errors as readRawDepth for a
/// missing or undecodable file.
cv::Mat readColourImage(const std::string& path, const std::string& where);

struct DepthConversion {
  /// Raw units per metre (5000 for TUM, 1000 for 7-Scenes millimetres). Must be > 0.
  double scale = 5000.0;
  /// Treat raw 65535 as invalid (0 m) rather than as 65535/scale m. 7-Scenes marks missing
  /// readings with it; at TUM's scale it would be 13.1 m, beyond any Kinect, so true is safe.
  bool saturated_is_invalid = true;
};

/// Converts raw CV_16UC1 depth to metres (CV_32FC1, 0 = invalid). Throws core::ParameterError
/// on a non-positive scale or a raw image of another type.
cv::Mat rawDepthToMetres(const cv::Mat& raw, const DepthConversion& conversion);

}  // namespace tessera::datasets
