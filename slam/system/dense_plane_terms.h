#pragma once
// Stage 3's dense evidence (motion::PlaneMotionOptions::dense_weight): every plane's own dense
// motion (track::estimateSegmentMotions on the two frames' pyramids) attached to its
// observation as a quadratic term of e_i, and the observation re-classified (a plane that the
// keypoints leave unmeasured can be measured by its pixels).
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_observations.h"
#include "slam/segment/frame_segmentation.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::system {

/// Attaches the terms to `observations` (one per plane of `cur`, in plane order) when
/// options.dense_weight > 0; every plane's dense motion starts at `initial` (the camera motion
/// expected for the frame).
/// With options.dense_previous_start and `previous` (per previous-frame plane, its dense
/// motion in the previous frame pair), a plane associated with a previous plane that had one
/// may start there instead (track::estimateSegmentMotions' alternatives): a box keeps its
/// motion from frame to frame, the camera's motion is 1-2 cm away from it.
void attachDensePlaneTerms(std::vector<motion::PlaneObservation>& observations,
                           const track::FramePyramid& prev, const track::FramePyramid& cur,
                           const segment::FrameSegmentation& seg, const core::SE3& initial,
                           const motion::PlaneMotionOptions& options,
                           const track::TrackOptions& track_options,
                           const std::vector<std::optional<core::SE3>>* previous = nullptr);

/// Per plane of `result`, its dense motion (nullopt without one): DenseEvidence::previous for
/// the next frame.
std::vector<std::optional<core::SE3>> denseMotions(const motion::MultimotionResult& result);

/// The two frames' pyramids and the dense solver's options for the dense evidence.
struct DenseEvidence {
  const track::FramePyramid* prev = nullptr;
  const track::FramePyramid* cur = nullptr;
  core::SE3 initial;  ///< where every plane's dense motion starts
  const track::TrackOptions* track_options = nullptr;
  /// The previous frame pair's dense motions per previous plane (denseMotions), or null.
  const std::vector<std::optional<core::SE3>>* previous = nullptr;
};

/// Stages 3-4 from the outputs of stages 1-2 (motion::segmentMultimotion's stage-1-2
/// overload) with the dense terms attached when `dense` is given; its observations' time
/// includes the dense motions. `tessera run` and `tessera segment`.
motion::MultimotionResult segmentMultimotionWithDense(
    const segment::FrameSegmentation& prev, const segment::FrameSegmentation& cur,
    const motion::FrameFeatures& prev_features, const motion::FrameFeatures& cur_features,
    const std::vector<motion::KeypointMatch>& matches, const motion::PlaneAssociation& association,
    const motion::MultimotionOptions& options, const std::optional<core::SE3>& motion_prior,
    const DenseEvidence* dense, const motion::RelativeMotionHistory* history = nullptr,
    const motion::RelativeMotionHistory* baseline = nullptr,
    const motion::StatisticScales& scales = {});

}  // namespace tessera::system
