#pragma once
// Stage 2b: matching ORB keypoints between consecutive frames (Hamming distance, Lowe ratio,
// cross check). Brute force (64-bit popcount): with ~1000 features per frame ~2-4 ms, exactly
// reproducible, which an approximate index is not.
#include <vector>

#include "slam/motion/motion_options.h"
#include "slam/motion/plane_features.h"

namespace tessera::motion {

struct KeypointMatch {
  int prev = -1;     ///< keypoint index in the previous frame
  int cur = -1;      ///< keypoint index in the current frame
  int distance = 0;  ///< Hamming distance, bits
};

/// Matches `cur` against `prev`; sorted by current index. Deterministic.
std::vector<KeypointMatch> matchFeatures(const FrameFeatures& prev, const FrameFeatures& cur,
                                         const MatchOptions& options = {});

/// The same on two descriptor matrices (one row per keypoint; indices are rows), e.g. the row
/// ranges of one plane's keypoints (PlaneBaseline).
std::vector<KeypointMatch> matchDescriptors(const cv::Mat& prev, const cv::Mat& cur,
                                            const MatchOptions& options = {});

}  // namespace tessera::motion
