#pragma once
// Frames that repeat the previous frame's colour or depth image bit for bit
// (SystemOptions::skip_repeated_frames): `tessera run`, `tessera segment` and `tessera info` all
// recognise them here. Exact on purpose: a real sensor's noise changes every image, so any equal
// pair is repeated data (a driver re-sending its last buffer), and a tolerance would have to be
// tuned per sensor.
#include <opencv2/core.hpp>

namespace tessera::system {

/// True when `a` and `b` have the same size and type and every byte is equal. An empty image
/// equals nothing (there is no previous frame).
bool sameImage(const cv::Mat& a, const cv::Mat& b);

/// Which of a frame's images repeat the previous frame's.
enum class Repeat { kNone, kColour, kDepth, kBoth };

/// "", "colour", "depth", "colour+depth": the spelling of run.json and segment's JSON.
const char* repeatName(Repeat r);

/// Compares every frame with the one before it.
class RepeatedFrameDetector {
 public:
  /// Which of `bgr` and `depth` repeat the previous call's images (kNone on the first call);
  /// then keeps copies of these (the caller's buffers may be reused for the next frame).
  Repeat next(const cv::Mat& bgr, const cv::Mat& depth);

 private:
  cv::Mat last_bgr_, last_depth_;
};

}  // namespace tessera::system
