#pragma once
// Parameters of stage 2 (features per plane and plane association): the one options struct of
// the stage. Defaults after ORB-SLAM2 (features) and the paper (association thresholds).
#include "slam/core/depth_noise.h"

namespace tessera::motion {

struct FeatureOptions {
  /// ORB features per VGA image (ORB-SLAM2: 1000), scaled with the image area.
  int max_features = 1000;
  /// Pyramid scale factor and levels (ORB-SLAM2: 1.2, 8).
  double scale_factor = 1.2;
  int levels = 8;
  /// FAST threshold (ORB-SLAM2's initial 20; it retries with 7 in cells without corners, we
  /// retry the whole image with `fast_threshold_min` when fewer than half the wanted features
  /// are found: texture-poor frames would otherwise starve the per-plane motion).
  int fast_threshold = 20;
  int fast_threshold_min = 7;
  /// Keypoints are spread over a grid of cells (ORB-SLAM2 spreads them with a quad-tree) so that
  /// every plane gets some, not only the most textured one: at most
  /// ceil(max_features / cells) strongest per cell, the rest filled by global response order.
  int grid_cols = 8;
  int grid_rows = 6;
  /// Depth-noise model for the 3D keypoint covariances.
  core::DepthNoiseModel noise;
  /// A keypoint on a plane is dropped when its depth sample is farther than this many axial
  /// sigmas from the plane's depth along its ray (0: off, the default). Measured with 3
  /// (ours-prior presets 120 frames / `ours` real, ATE cm): 7-Scenes kitchen 0-299 5.29 -> 5.06,
  /// fr1/desk-9 1.56 -> 1.49, pass-behind 3.55 -> 3.29, long-loop 4.43 -> 4.28, overtake 5.61
  /// -> 5.51, but transfer 1.37 -> 1.65, robot-turn 1.68 -> 1.84, stop-restart 3.67 -> 3.76;
  /// static share unchanged (0.49 -> 0.50 on kitchen). Replacing the depth by the plane's
  /// (instead of dropping) gave kitchen 4.85 but overtake 7.09. Off until a wider sweep decides.
  double plane_depth_gate = 0.0;
  /// Depth of a keypoint on a plane from two measurements: its depth sample and the plane's
  /// depth along its (sub-pixel) ray, the latter with standard deviation plane_depth_sigma x z
  /// (a plane fitted to thousands of pixels is far more precise than one sample at 2-4 m, but
  /// real planes are not flat to the sensor and their fits change with their extent: 1.7 mm
  /// median across frames on 7-Scenes for stable extents, docs/motion.md). Fused by inverse
  /// variance, and the point's covariance follows (pixel noise then moves the point along the
  /// plane, not along the ray). A sample farther than 3 combined sigmas from the plane is kept
  /// as it is (a corner off the plane). 0 = off (the sample alone). Measured in session 14
  /// with 0.002 (docs/motion.md): stage 4's bodies get about twice as accurate (static body
  /// median 3.6 -> 1.9 mm on long-loop, 4.2 -> 3.8 mm on 7-Scenes kitchen; moving bodies on
  /// transfer 94 -> 34 mm), but `tessera run` loses (ATE geometric mean 1.10 synthetic, 1.08
  /// real-based; static 1.37 -> 2.42 cm): stage 5 weighs the bodies by their covariance, and
  /// tighter bodies pull the camera harder toward their remaining, frame-correlated errors.
  double plane_depth_sigma = 0.0;

  /// Throws core::ParameterError naming the invalid field.
  void validate() const;
};

struct MatchOptions {
  /// Hamming distance limit (ORB-SLAM2's TH_HIGH = 100 of 256 bits; we are stricter because
  /// consecutive frames at 30 Hz change little and wrong matches across moving objects hurt).
  int max_hamming = 64;
  /// Lowe ratio of best to second-best distance (ORB-SLAM2 uses 0.6-0.9 by context).
  double ratio = 0.8;
  /// Keep only mutual best matches (cross check).
  bool cross_check = true;
};

struct AssociationOptions {
  /// Candidate planes: normals within this angle (paper: 10 deg) ...
  double max_normal_angle_deg = 10.0;
  /// ... and point-to-plane distance below this, metres (paper: 0.1 m), measured both ways
  /// between each centroid and the other plane, the larger counting.
  double max_plane_distance = 0.1;
  /// Among candidates the largest Jaccard index of the pixel masks wins; below this no match
  /// (two planes that do not overlap at all in the image are different surfaces).
  double min_jaccard = 0.1;
  /// Masks are compared on every `stride`-th pixel in both directions (2: 4x faster, the Jaccard
  /// index of planes >= 3000 px changes by < 1 %).
  int stride = 2;
};

}  // namespace tessera::motion
