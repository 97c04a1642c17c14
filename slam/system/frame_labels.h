#pragma once
// Per-pixel labels of one frame in the prediction convention of docs/labels.md:
//   0          static (the segment's gamma >= the static threshold)
//   1..65533   dynamic pixel on a plane: the track id of its rigid body (body_tracks.h)
//   65534      dynamic pixel on a super-pixel (non-planar: people, clutter)
//   65535      no valid depth (no segment)
#include <cstdint>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/segment/frame_segmentation.h"

namespace tessera::system {

inline constexpr std::uint16_t kLabelStatic = 0;
inline constexpr std::uint16_t kLabelDynamicNonPlanar = 65534;
inline constexpr std::uint16_t kLabelNoDepth = 65535;

/// Labels from the segment scores. `gamma` has one entry per segment (size P + S);
/// `plane_track` one per plane, the track id for a dynamic plane (0 = none: then 65534).
/// Throws core::ParameterError when the sizes disagree with the segmentation.
cv::Mat labelsFromGamma(const segment::FrameSegmentation& seg, const std::vector<double>& gamma,
                        double static_threshold, const std::vector<int>& plane_track);

/// Labels of a variant without segmentation (static world): 0 where depth is valid (finite and
/// > 0), 65535 elsewhere. `depth` CV_32FC1 metres.
cv::Mat staticLabels(const cv::Mat& depth);

/// Labels of a frame that was not measured because an image repeats the previous frame's
/// (SystemOptions::skip_repeated_frames): `previous` (the last frame's labels, CV_16UC1) where
/// both frames have depth, 65535 where `depth` has none, 0 where only `depth` has (a surface the
/// method has not judged: static, as the static-world variants say). An empty or differently
/// sized `previous` gives staticLabels(depth).
cv::Mat repeatedLabels(const cv::Mat& previous, const cv::Mat& depth);

}  // namespace tessera::system
