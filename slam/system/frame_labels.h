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

}  // namespace tessera::system
