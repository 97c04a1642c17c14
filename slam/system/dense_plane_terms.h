#pragma once
// Stage 3's dense evidence (motion::PlaneMotionOptions::dense_weight): every plane's own dense
// motion (track::estimateSegmentMotions on the two frames' pyramids) attached to its
// observation as a quadratic term of e_i, and the observation re-classified (a plane that the
// keypoints leave unmeasured can be measured by its pixels).
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_observations.h"
#include "slam/segment/frame_segmentation.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::system {

/// Attaches the terms to `observations` (one per plane of `cur`, in plane order) when
/// options.dense_weight > 0; every plane's dense motion starts at `initial` (the camera motion
/// expected for the frame). Returns the number of planes that got a term.
int attachDensePlaneTerms(std::vector<motion::PlaneObservation>& observations,
                          const track::FramePyramid& prev, const track::FramePyramid& cur,
                          const segment::FrameSegmentation& seg, const core::SE3& initial,
                          const motion::PlaneMotionOptions& options,
                          const track::TrackOptions& track_options);

}  // namespace tessera::system
