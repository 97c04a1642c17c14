#pragma once
// The per-frame pipeline (DESIGN.md's slam/system): a facade a user drives frame by frame, in
// the spirit of ORB-SLAM2's System::TrackRGBD, that wires the stages and owns the state that
// lives across frames (the reference frame's pyramid, segmentation, features, plane and body
// ids, the last motion).
//
//   system::System slam(options, K, start_pose);
//   for (...) {
//     system::FrameInput in{bgr, depth_m, stamp, odometry_pose};   // odometry optional
//     const system::FrameResult r = slam.track(in);
//     r.pose;     // camera-to-world
//     r.labels;   // CV_16UC1, docs/labels.md
//     r.timings;  // per-stage ms
//   }
//
// Per frame t (variants ours / ours-prior; the others skip stages, see variant.h):
//   1 segment::FrameSegmenter                   planes, super-pixels, graphs (input resolution)
//   2 motion::FeatureExtractor, matchFeatures,  ORB per plane, matches, plane association with
//     associatePlanes + PlaneIdTracker          persistent plane ids
//   3-4 motion::segmentMultimotion              rigid bodies with motion priors, b per E_p edge
//   5 track::JointTracker                       T_prev_cur and gamma per segment, with
//                                               SegmentPriors from 3-4 and xi~_c = the odometry
//                                               increment odom_{t-1}^-1 odom_t
//   6 map::refineAgainstModel, SurfelMap::fuse  (map.enabled) T_prev_cur refined against the
//                                               map rendered at pose_{t-1}; static pixels fused
//   pose_t = pose_{t-1} T_prev_cur; labels from gamma; frame t becomes the reference of t+1.
// Not measured, and never the reference (FrameResult::tracked false, `fallback` says why): a
// frame without enough valid depth, and a frame whose colour or depth image repeats the
// previous frame's bit for bit (SystemOptions::skip_repeated_frames; stale sensor data).
#include <memory>
#include <opencv2/core.hpp>
#include <optional>
#include <string>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/motion/statistic_calibration.h"
#include "slam/system/system_options.h"

namespace tessera::system {

struct FrameInput {
  /// CV_8UC3, OpenCV's BGR order (as datasets::TumFrame::rgb).
  cv::Mat bgr;
  /// CV_32FC1 metres, 0/NaN/inf = invalid. Empty = the frame has no depth.
  cv::Mat depth;
  double stamp = 0.0;
  /// Odometry pose of this frame (camera-to-world in the odometry's own world); only its
  /// increments are used. Required by the variants that need a prior.
  std::optional<core::SE3> odometry;
};

/// Wall-clock milliseconds per stage of one frame (0 for a stage the variant skips). Stages that
/// run side by side overlap (ORB beside `segment`, features + matching beside association +
/// pyramid, with more than one OpenCV thread), so they add up to more than `total`.
struct StageTimings {
  double segment = 0;      ///< stage 1
  double features = 0;     ///< the ORB pass (beside stage 1) + tying keypoints to segments
  double matching = 0;     ///< keypoint matching
  double association = 0;  ///< plane association and ids
  double multimotion = 0;  ///< stages 3-4
  double pyramid = 0;      ///< the dense solver's frame pyramid
  double track = 0;        ///< the dense solver (or the OpenCV peer's odometry)
  double map = 0;          ///< stage 6: prediction, refinement and fusion (map.enabled)
  double labels = 0;       ///< label image and body track ids
  double total = 0;        ///< the whole track() call

  /// (name, value) in the order above, for tables and JSON.
  std::vector<std::pair<const char*, double>> named() const;
};

struct FrameResult {
  double stamp = 0.0;
  std::size_t index = 0;  ///< frames fed so far, minus one
  /// Camera-to-world.
  core::SE3 pose;
  /// Motion from the reference frame (the last frame with depth) to this one, T_ref_cur.
  core::SE3 T_prev_cur;
  /// CV_16UC1 per-pixel labels (docs/labels.md), the input's size.
  cv::Mat labels;
  /// False when the variant's estimator did not produce this frame's motion (the first frame,
  /// no valid depth, a solver that reported failure): `fallback` says what was used instead.
  bool tracked = true;
  std::string fallback;
  /// Valid depth pixels over all pixels.
  double valid_depth_share = 0.0;
  /// Share of valid pixels labelled static (1 for the static-world variants).
  double static_share = 1.0;
  int planes = 0;
  int superpixels = 0;
  int bodies = 0;
  int dynamic_tracks = 0;  ///< distinct track ids in `labels`
  /// Stage 5 collapsed from its first start and this frame's motion and labels come from a
  /// restart (track::TrackOptions::restart_static_share).
  bool track_restarted = false;
  /// When stage 4 ran: the divisors its tests were given (motion::StatisticCalibration, the
  /// multimotion.calibration_* options; 1 = the noise model as it is).
  std::optional<motion::StatisticScales> statistic_scales;
  /// "colour", "depth" or "colour+depth" when that image repeats the previous frame's bit for
  /// bit and the frame was not measured (SystemOptions::skip_repeated_frames); else empty.
  std::string repeated;
  /// Stage 6 (map.enabled): the motion was refined against the map's prediction; surfels in
  /// the map after this frame's fusion.
  bool map_refined = false;
  int map_surfels = 0;
  /// The refinement's change of stage 5's motion (translation m, rotation deg; 0 when not
  /// applied), the share of static pixels the prediction covered, and the exposure gain.
  double map_correction_m = 0.0;
  double map_correction_deg = 0.0;
  double map_coverage = 0.0;
  double map_gain = 1.0;
  /// Segments stage 5 called dynamic that the keyframe veto labelled static
  /// (map.keyframe_veto_ratio; 0 when off).
  int keyframe_cleared = 0;
  /// Exposure gain of this frame against the reference (track::estimateExposureGain; 1 when
  /// not estimated).
  double exposure_gain = 1.0;
  StageTimings timings;
};

class System {
 public:
  /// `start_pose`: camera-to-world pose of the first frame (ground truth's first pose, or
  /// identity). Throws core::ParameterError for invalid options or intrinsics.
  System(const SystemOptions& options, const core::Intrinsics& K,
         const core::SE3& start_pose = core::SE3());
  ~System();
  System(const System&) = delete;
  System& operator=(const System&) = delete;

  /// Processes the next frame. Throws core::ParameterError for images of the wrong type or
  /// size, and core::InputError "frame N (stamp S): ..." when the variant needs odometry and
  /// the frame has none. Deterministic for any thread count.
  FrameResult track(const FrameInput& input);

  /// The options as run (variant adjustments applied).
  const SystemOptions& options() const { return options_; }
  const core::Intrinsics& intrinsics() const { return K_; }
  /// Writes the background map's stable surfels as PLY (map::SurfelMap::writePly); false when
  /// the run has no map (map.enabled off, or a variant without the dense solver).
  bool writeMap(const std::string& path) const;

 private:
  struct State;
  SystemOptions options_;
  core::Intrinsics K_;
  std::unique_ptr<State> state_;
};

}  // namespace tessera::system
