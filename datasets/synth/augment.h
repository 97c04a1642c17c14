#pragma once
// Augments a real TUM-layout RGB-D sequence with ground truth by rendering moving planar box
// stacks (and optionally a person) into it: the objects live in the world frame of the ground
// truth, are rendered with the sequence's intrinsics and ground-truth camera poses, and are
// composited by depth with the real frames. The output has the layout of `tessera synth`
// (generator.h), so every evaluation that runs on synthetic sequences runs on augmented ones.
// Docs: docs/synth.md, "Augmenting real sequences".
#include <cstdint>
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "datasets/synth/sensor_model.h"

namespace tessera::synth {

struct AugmentOptions {
  /// Real sequence folder (TUM layout, datasets::TumSequence); every used frame needs a
  /// ground-truth pose.
  std::string sequence_dir;
  /// Output folder; created if needed.
  std::string out_dir;
  /// Number of moving box stacks; 0 is allowed (only a person, or a plain re-encoding).
  int objects = 2;
  /// Add a walking person that crosses in front of the camera.
  bool person = false;
  /// Seed of object sizes, distances, phases, textures and sensor noise.
  std::uint64_t seed = 1;
  /// Use only the first N frames; <= 0 = all.
  int frames = 0;
  /// Distance of the stacks in front of the camera along its viewing direction, metres; each
  /// stack draws its own from this range so that stacks occlude each other at times.
  /// 1.3-2.2 m: on 7-Scenes kitchen and TUM fr1/desk this gives a mean dynamic share of
  /// ~30-50 % with peaks above 50 % (0.8-1.5 m gave 78 % mean, 98 % max: implausibly full).
  double min_distance = 1.3;
  double max_distance = 2.2;
  /// Amplitude of the sideways sway, metres, and its period, seconds: slow enough that a
  /// stack stays in view for most of the sequence yet moves relative to the background.
  double sway_amplitude = 0.4;
  double sway_period = 12.0;
  /// Height of the camera above the virtual floor the stacks stand on, metres (the real
  /// floor is unknown; "up" is taken from the mean camera -y axis).
  double camera_height = 1.0;
  /// Add the sensor model's noise to the rendered pixels (never to the real ones). false: the
  /// ideal renders are composited (tests).
  bool sensor_noise = true;
  /// Drop real depth in the projector shadow of the rendered objects and in a one-pixel band
  /// beside their depth edges, as a real sensor would.
  bool shadows = true;
  /// The sensor model for the rendered pixels; its baseline also sets the shadow width.
  SensorOptions sensor;
  /// Optional scene YAML (scene_yaml.h) whose objects and people replace the generated ones;
  /// their coordinates are in the virtual-floor frame described in docs/synth.md.
  std::string scene_file;
  /// PNG compression: kPngFast (-1, sequence_writer.h) or a zlib level 0-9.
  int png_compression = -1;
};

struct AugmentResult {
  int frames = 0;
  /// Per frame: valid-depth pixels where a rendered object won, over valid-depth pixels.
  std::vector<double> dynamic_share;
  double dynamic_share_mean = 0.0;
  double dynamic_share_max = 0.0;
  std::string out_dir;
};

/// Composites one frame, in place on `depth` (CV_32F metres, 0 = missing) and `bgr`: a rendered
/// pixel (instance != 0, depth > 0) wins where it is nearer than the real depth or the real
/// depth is missing. Returns the instance ids of the winners (CV_16U, 0 = real). With
/// `shadow_fb` > 0 (focal length times projector baseline, pixel metres) real depth in the
/// objects' projector shadow and beside their depth edges (relative jump `edge_jump_rel`) is
/// dropped. Exposed for the tests.
cv::Mat compositeFrame(cv::Mat& depth, cv::Mat& bgr, const cv::Mat& render_depth,
                       const cv::Mat& render_bgr, const cv::Mat& render_instance,
                       double shadow_fb, double edge_jump_rel);

/// Runs the augmentation. Throws core::InputError naming the file or frame for unreadable
/// input or a frame without ground truth, core::ParameterError for invalid options.
AugmentResult augmentSequence(const AugmentOptions& options);

}  // namespace tessera::synth
