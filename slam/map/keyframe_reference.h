#pragma once
// Stage 6 without a map (MapOptions::keyframe_max_frames): the static pixels of the current
// frame aligned to a keyframe, the finest level of an earlier frame, with the refinement of
// model_alignment.h. Frame-to-frame tracking accumulates every frame's error; against a
// keyframe the error of the frames in between cancels, as long as the keyframe's view is real
// (no fused surfels carrying other views' depth distortion, docs/map.md "Session 13") and the
// static pixels are static.
//
//   map::KeyframeReference kf(options.keyframe_max_frames);
//   per frame, after stage 5 (T = its T_prev_cur, reference_pose the previous frame's pose):
//     const map::RefinementResult r =
//         kf.refine(in, reference_pose, T, map_options, track_options);  // T refined if applied
//     kf.advance(cur_finest, reference_pose * T, measured, r.applied);
#include <optional>

#include "slam/core/se3.h"
#include "slam/map/map_options.h"
#include "slam/map/model_alignment.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::map {

class KeyframeReference {
 public:
  /// A keyframe serves at most `max_frames` frames after its own (>= 1).
  explicit KeyframeReference(int max_frames);

  bool valid() const { return valid_; }
  /// The keyframe's level: what the keyframe veto judges against.
  const track::PyramidLevel& level() const { return level_; }
  /// T_kf_prev for the previous frame at `reference_pose`, re-orthonormalised (the poses are
  /// products of many frames' motions); T_kf_cur = chainTo(reference_pose) * T_prev_cur.
  core::SE3 chainTo(const core::SE3& reference_pose) const;

  /// Refines `T_prev_cur` (stage 5's motion from the previous frame, whose pose is
  /// `reference_pose`) against the keyframe. `in` as for refineAgainstModel with T_prev_cur
  /// semantics (model, initial and frame_chain are set here; odometry as T_prev_cur); the
  /// result's T_prev_cur is the refined motion from the previous frame. Not applied (and
  /// `T_prev_cur` unchanged) without a keyframe or when the refinement refuses.
  RefinementResult refine(RefinementInput in, const core::SE3& reference_pose,
                          core::SE3& T_prev_cur, const MapOptions& mo,
                          const track::TrackOptions& o) const;

  /// After the frame: `cur` becomes the keyframe (at `pose`) when there is none, when the
  /// keyframe has served max_frames frames, or when this frame's refinement was not applied
  /// (it no longer covers the frame); only a measured frame becomes one.
  void advance(const track::PyramidLevel& cur, const core::SE3& pose, bool measured, bool refined);

 private:
  int max_frames_;
  bool valid_ = false;
  track::PyramidLevel level_;  // shares the frame's images (cv::Mat reference counts)
  core::SE3 pose_;
  int age_ = 0;
};

}  // namespace tessera::map
