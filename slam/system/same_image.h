#pragma once
// Bit-for-bit equality of two images: how the pipeline recognises a frame whose colour or depth
// image is the previous frame's again (SystemOptions::skip_repeated_frames). Exact on purpose: a
// real sensor's noise changes every image, so any equal pair is repeated data, and a tolerance
// would have to be tuned per sensor.
#include <opencv2/core.hpp>

namespace tessera::system {

/// True when `a` and `b` have the same size and type and every byte is equal. An empty image
/// equals nothing (there is no previous frame).
bool sameImage(const cv::Mat& a, const cv::Mat& b);

}  // namespace tessera::system
