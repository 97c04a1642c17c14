#pragma once
// Label images of the evaluation: single-channel 16-bit PNGs whose values are ids. The value
// conventions of ground-truth masks and of predictions are in docs/labels.md.
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

namespace tessera::eval {

/// Prediction values (docs/labels.md). Ground-truth masks use 0 = static and k > 0 = instance k.
inline constexpr std::uint16_t kLabelStatic = 0;
inline constexpr std::uint16_t kLabelLastTrack = 65533;         ///< tracks are 1..65533
inline constexpr std::uint16_t kLabelDynamicNonPlanar = 65534;  ///< person, unassigned motion
inline constexpr std::uint16_t kLabelUnknown = 65535;           ///< no valid depth / unlabelled

/// True for the predicted values that mean "moving": a track id or the non-planar label.
inline bool isDynamicPrediction(std::uint16_t v) { return v != kLabelStatic && v != kLabelUnknown; }

/// Reads a PNG unchanged and checks it is single-channel 16-bit (CV_16UC1). `kind` names the
/// image in messages ("label image", "depth image"). Throws core::InputError naming the file when
/// it is missing, unreadable, 8-bit (a common mistake: ids above 255 would be lost) or has more
/// than one channel.
cv::Mat readLabelImage(const std::string& path, const std::string& kind = "label image");

/// Writes a CV_16UC1 image as a PNG atomically. Throws core::ParameterError for another type and
/// core::InputError when the file cannot be written.
void writeLabelImage(const std::string& path, const cv::Mat& labels);

/// The distinct nonzero values of a CV_16UC1 image, ascending (the ids visible in a GT mask).
std::vector<int> nonzeroLabels(const cv::Mat& labels);

}  // namespace tessera::eval
