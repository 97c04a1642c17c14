#pragma once
// Stage 2a: ORB keypoints of a frame with their 3D positions, depth-noise covariances and the
// segment (plane or super-pixel) they lie on, so that every plane carries its own features for
// the per-plane motion of eq. 2.
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/motion/motion_options.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::motion {

struct FrameFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< level-0 pixel coordinates
  cv::Mat descriptors;                  ///< CV_8U, one 32-byte ORB row per keypoint
  std::vector<core::Vec3> points;       ///< camera-frame 3D positions, metres
  std::vector<core::Mat3> covariances;  ///< of `points`, m^2
  std::vector<int> segment;             ///< segment index i(p) of the keypoint (>= 0)
  /// Keypoint indices per plane (size P of the segmentation); super-pixel keypoints are only in
  /// `segment`.
  std::vector<std::vector<int>> per_plane;
  double ms = 0;  ///< wall-clock time of extraction (detect + attach)

  std::size_t size() const { return keypoints.size(); }
};

/// The ORB keypoints and descriptors of one frame before they are tied to its segmentation:
/// the grid's selection, in ORB's coarse-to-fine order (by octave, strongest first within one).
struct OrbFeatures {
  std::vector<cv::KeyPoint> keypoints;  ///< level-0 pixel coordinates
  cv::Mat descriptors;                  ///< CV_8U, one 32-byte row per keypoint
  double ms = 0;                        ///< wall-clock time of detect()
};

/// Owns the ORB detector (created once, reused for every frame).
class FeatureExtractor {
 public:
  explicit FeatureExtractor(const FeatureOptions& options = {});

  /// `bgr` CV_8UC3 or grey CV_8UC1; `depth` CV_32F metres (0/NaN = invalid); `seg` of the same
  /// frame. Only keypoints with valid depth on a segment are kept. Deterministic.
  /// = attach(detect(bgr, depth), depth, K, seg).
  FrameFeatures extract(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
                        const segment::FrameSegmentation& seg) const;

  /// The ORB pass alone (nearly all of extract's time). ORB looks only where the depth is valid
  /// (> 0 and finite), which is exactly where a segmentation has a segment (the invariant of
  /// segment::FrameSegmentation::segment_labels), so it needs no segmentation: System runs it
  /// beside the segmenter. `image` CV_8UC3 BGR or CV_8UC1 grey (the same features either way).
  OrbFeatures detect(const cv::Mat& image, const cv::Mat& depth) const;

  /// Ties `orb` (of this frame) to `seg`: 3D point, covariance and segment of every keypoint;
  /// drops keypoints whose rounded pixel has no valid depth or no segment.
  FrameFeatures attach(const OrbFeatures& orb, const cv::Mat& depth, const core::Intrinsics& K,
                       const segment::FrameSegmentation& seg) const;

  const FeatureOptions& options() const { return opt_; }

 private:
  FeatureOptions opt_;
  cv::Ptr<cv::ORB> orb_;
  cv::Ptr<cv::ORB> orb_low_;  ///< same with fast_threshold_min, for texture-poor frames
};

/// Spreads keypoints over a grid: at most ceil(max / cells) of the strongest per cell, then the
/// remaining budget by global response. Ties broken by position so the result never depends on
/// the detector's internal order. Exposed for tests.
std::vector<cv::KeyPoint> distributeKeypoints(std::vector<cv::KeyPoint> kps, int max_features,
                                              int width, int height, int grid_cols, int grid_rows);

}  // namespace tessera::motion
