#pragma once
// Stage 4's long baseline (MultimotionOptions::baseline_frames): the relative motion of every
// pair of planes measured directly between the current frame and a frame k back.
//
// Why. A stack that starts from rest and accelerates slowly (synthetic `long-loop`: 0.1 ->
// 3 mm per frame over a second) stays inside the per-frame test's noise, and the history
// (relative_motion_history.h) sums the per-frame relative motions, whose noise grows as
// sqrt(k) over k frames. Keypoints matched directly against frame t - k measure the
// displacement accumulated over the k frames with the noise of one pair: the test's
// non-centrality grows as k^2 for a steady mover, as k for the history.
//
// What. The reference keeps the planes, ORB features and persistent plane ids of the last k
// frames. For the current frame the oldest of them (k frames back once the ring is full, at
// least 2) is the baseline reference: a current plane is associated with the reference plane
// of the same persistent id (motion::PlaneIdTracker: the chain of consecutive associations),
// its keypoints are matched against that plane's keypoints only (the consecutive frames'
// matcher, per plane: far fewer comparisons than all against all, and no match across
// surfaces), and every plane's own keypoint motion over the baseline is solved as in eq. 2
// (without the plane term, see compare()). The pairs' statistic is RelativeMotionHistory's
// with a single step: the chi-square (6 dof) of delta = log(T_j T_i^-1) under cov_i + cov_j,
// compared with the same lambda_2 as the per-frame f.
#include <deque>
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/motion/motion_options.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_features.h"
#include "slam/motion/relative_motion_history.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::motion {

class PlaneBaseline {
 public:
  /// `frames` >= 2: the ring's length k (the baseline reference is k frames back).
  explicit PlaneBaseline(int frames);

  struct Comparison {
    /// Over the current frame's planes; planes() == 0 when there was no reference.
    RelativeMotionHistory pairs;
    int age = 0;      ///< frames between the reference and the current frame (0 = none)
    int matches = 0;  ///< keypoint matches against the reference
  };

  /// The baseline pairs of the current frame (its planes, features and persistent plane ids;
  /// `T_ref_cur`: a guess of the camera motion since the reference, whose rotation whitens the
  /// keypoints' noise, identity if none). With `parallel` the planes' solves spread over
  /// cv::parallel_for_ (the same result either way).
  Comparison compare(const segment::FrameSegmentation& cur, const FrameFeatures& cur_features,
                     const std::vector<int>& plane_ids, const std::optional<core::SE3>& T_ref_cur,
                     const MatchOptions& matching, const PlaneMotionOptions& options,
                     bool parallel = true) const;

  /// Appends a frame (after its own stage 4) with its camera-to-world pose, dropping the
  /// oldest beyond k. `features.per_plane` must list the keypoints of every plane of `seg`
  /// (FeatureExtractor::attach does); only those are kept.
  void push(const segment::FrameSegmentation& seg, const FrameFeatures& features,
            const std::vector<int>& plane_ids, const core::SE3& pose);
  /// Forgets every frame (the persistent ids broke, or the frame had no data).
  void clear() { ring_.clear(); }

  /// Pose of the frame compare() would use (null without one).
  const core::SE3* referencePose() const;
  int size() const { return static_cast<int>(ring_.size()); }

 private:
  struct Frame {
    segment::FrameSegmentation planes;  // only `planes` filled
    FrameFeatures features;
    std::vector<int> ids;
    core::SE3 pose;
  };
  int frames_;
  std::deque<Frame> ring_;
};

}  // namespace tessera::motion
