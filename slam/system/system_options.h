#pragma once
// Every parameter of the per-frame pipeline in one struct, with the stages' own option structs
// nested, loadable from one YAML file (`tessera run --config FILE.yaml`):
//
//   variant: ours-prior          # optional; --variant wins
//   min_valid_depth_fraction: 0.05
//   segment:     {min_plane_pixels: 3000, ...}        # segment::SegmentOptions fields
//   features:    {max_features: 1000, ...}            # motion::FeatureOptions
//   matching:    {max_hamming: 64, ratio: 0.8, cross_check: true}
//   association: {max_normal_angle_deg: 10, ...}
//   association_uses_prior: true
//   multimotion: {lambda_2: 30, plane: {lambda_h: 1e4}, prior: {inlier_chi2: 11.34}}
//   track:       {...}                                # track::TrackOptions fields
//   opencv:      {max_depth: 4.0, ...}                # OpenCvOdometryOptions
//   map:         {enabled: true, ...}                 # map::MapOptions (stage 6)
//
// Unknown keys are errors naming the file and the key. docs/run.md lists every field.
#include <nlohmann/json.hpp>
#include <string>

#include "slam/map/map_options.h"
#include "slam/motion/motion_options.h"
#include "slam/motion/multimotion_options.h"
#include "slam/segment/segment_options.h"
#include "slam/system/opencv_odometry.h"
#include "slam/system/variant.h"
#include "slam/track/track_options.h"

namespace tessera::system {

/// map.keyframe_max_frames of `ours` and ours-prior when left at -1 (MapOptions).
constexpr int kOursKeyframeFrames = 10;

struct SystemOptions {
  /// Which method runs (variant.h). ours-prior is the paper's method with its odometry prior.
  Variant variant = Variant::kOursPrior;
  segment::SegmentOptions segment;
  motion::FeatureOptions features;
  motion::MatchOptions matching;
  motion::AssociationOptions association;
  /// Warp the previous planes with the motion prior (odometry, or constant velocity for `ours`)
  /// before plane association. At 30 Hz the paper compares the frames as if the camera stood
  /// still; with a robot turning at 60 deg/s the masks move by ~10 % of the image per frame, so
  /// the prior's warp keeps the Jaccard index of true matches high at almost no cost.
  bool association_uses_prior = true;
  motion::MultimotionOptions multimotion;
  track::TrackOptions track;
  OpenCvOdometryOptions opencv;
  /// Stage 6: the background surfel map and the frame-to-model refinement.
  map::MapOptions map;
  /// A frame with fewer valid depth pixels than this share of the image is treated as a frame
  /// without depth: its motion is the prior's (or the constant-velocity model's), it is flagged,
  /// and it does not become the reference of the next frame. 5 %: below it the dense solver and
  /// the plane stages have too little support to be trusted (a covered lens, a depth dropout).
  double min_valid_depth_fraction = 0.05;
  /// A frame whose colour image or depth image is bit for bit the previous frame's is not
  /// measured: a real sensor's noise never repeats an image exactly, so the repeat is stale data
  /// (a capture driver that re-sends its last buffer when it drops a frame; 7-Scenes' kitchen
  /// repeats both images every 4-5 frames and 49 times one stream alone, out of step with the
  /// other). Such a frame gets the prior's increment (ours-prior) or the constant-velocity model
  /// (the others) like a frame without depth, keeps the last frame's labels, and does not become
  /// the reference; the next frame is aligned against the last fresh one. Measuring it instead
  /// finds no motion where the camera moved (and, with one stream stale, aligns colour of one
  /// instant with depth of another); the constant-velocity model then expects no motion in the
  /// next frame. Off: every frame is measured (a noise-free render of a still camera repeats
  /// frames legitimately; the result is the same there, the extrapolated motion being identity).
  bool skip_repeated_frames = true;

  /// Throws core::ParameterError naming the first invalid field (of every nested struct).
  void validate() const;
  /// Reads overrides from a YAML file (see the header comment). Throws core::InputError naming
  /// the file and key for unknown keys, bad values or invalid options.
  static SystemOptions fromYaml(const std::string& path);
  /// The options as the variant actually runs them (variantAdjusted()), every field by name.
  nlohmann::ordered_json toJson() const;
  /// The options with the variant's fixed choices applied: dense-static turns the gamma
  /// estimation off; sf-like disables planes (min_plane_pixels above any image: every valid
  /// pixel goes to super-pixels). The System runs these.
  SystemOptions variantAdjusted() const;
};

}  // namespace tessera::system
