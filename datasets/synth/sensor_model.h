#pragma once
// A Kinect-v1-like RGB-D sensor model applied to ideal rendered buffers, so that a method tuned
// on synthetic sequences meets the same artefacts as on real recordings: depth noise growing
// with depth, lateral jitter at edges, disparity quantisation, missing depth out of range, at
// grazing angles and in the projector's shadow beside occluding edges, colour noise and a slowly
// drifting exposure. Every effect can be switched off; all defaults are on.
#include <cmath>
#include <cstdint>
#include <opencv2/core.hpp>
#include <random>
#include <vector>

#include "slam/core/intrinsics.h"

namespace tessera::synth {

struct SensorOptions {
  /// Axial depth noise sigma(z) = axial_a + axial_b (z - axial_z0)^2 metres: the Kinect v1
  /// model of Nguyen, Izadi and Lovell (3DIMPVT 2012), 1.2 mm at 0.4 m, 7 mm at 2 m, 2.3 cm at 4 m.
  bool axial_noise = true;
  double axial_a = 0.0012;
  double axial_b = 0.0019;
  double axial_z0 = 0.4;
  /// Lateral noise: depth is resampled from a neighbour offset by a rounded N(0, sigma) pixel
  /// shift (at VGA); edges become ragged as on a structured-light sensor (about 0.8 px there).
  bool lateral_noise = true;
  double lateral_sigma_px = 0.6;
  /// Disparity quantisation of a structured-light sensor: baseline 7.5 cm, 1/8 pixel
  /// sub-disparity steps, so the depth step is z^2 / (8 f b): 2.9 mm at 1 m, 11 mm at 2 m.
  bool quantisation = true;
  double baseline_m = 0.075;
  double subpixel_steps = 8.0;
  /// Valid depth range, metres (Kinect v1: about 0.45 - 4.5 m reliably).
  bool range_limits = true;
  double min_depth = 0.45;
  double max_depth = 4.5;
  /// Surfaces seen at more than this angle between ray and normal lose their depth with a
  /// probability rising linearly to 1 at grazing_full_deg (too little IR comes back).
  bool grazing_dropout = true;
  double grazing_start_deg = 70.0;
  double grazing_full_deg = 85.0;
  /// Projector shadow: the IR projector sits `baseline_m` to the side (+x, camera frame) of the
  /// depth camera, so background pixels just beside a foreground edge receive no pattern; the
  /// shadow is f b (1/z_fg - 1/z_bg) pixels wide. Also a one-pixel band of dropouts on both sides
  /// of depth discontinuities (mixed pixels), with this relative depth jump.
  bool shadows = true;
  double edge_jump_rel = 0.05;
  /// Colour: Gaussian noise per channel (levels) and an exposure gain following a slow random
  /// walk (auto-exposure hunting), clamped to [1 - exposure_range, 1 + exposure_range].
  bool colour_noise = true;
  double colour_sigma = 2.0;
  bool exposure_drift = true;
  double exposure_step = 0.004;
  double exposure_range = 0.12;
};

/// Noise comes from counter-based streams (fast_random.h) keyed by (seed, stage, row), so the
/// result depends only on the seed, never on the thread count or on which pixels are valid in
/// other rows. The exposure walk is the only state across frames: either stepped per call
/// (applyColour with an engine) or computed up front for a whole sequence (exposureWalk), so a
/// generator can process frames in any order.
class SensorModel {
 public:
  explicit SensorModel(const SensorOptions& opt = {}) : opt_(opt) {}

  /// Turns ideal camera-z depth (CV_32F metres, 0 = nothing) and per-pixel surface normals in
  /// the camera frame (CV_32FC3, optional: empty = no grazing dropout) into sensor depth, in
  /// place. Random draws: two rounded shifts from one 64-bit draw per pixel (lateral), one
  /// normal per surviving pixel (axial), one uniform per pixel at a grazing angle.
  void applyDepth(cv::Mat& depth, const cv::Mat& normals_cam, const core::Intrinsics& K,
                  std::uint64_t seed) const;
  /// As above with the seed drawn from `rng`.
  void applyDepth(cv::Mat& depth, const cv::Mat& normals_cam, const core::Intrinsics& K,
                  std::mt19937_64& rng) const {
    applyDepth(depth, normals_cam, K, rng());
  }
  /// Multiplies an 8-bit BGR image by the exposure gain `gain` (1 = none) and adds colour noise
  /// (if on), in place, rounding once. Does not touch the model's own walk.
  void applyColour(cv::Mat& bgr, std::uint64_t seed, double gain) const;
  /// Advances the model's exposure walk by one frame (a normal step from `rng`), then applies
  /// it and the colour noise (seeded from `rng`) to `bgr`.
  void applyColour(cv::Mat& bgr, std::mt19937_64& rng);

  /// The exposure gain of frames 0..n-1 of a sequence: the walk of stepExposure from 1, its
  /// steps drawn from its own stream of `seed` (all 1 when exposure_drift is off).
  std::vector<double> exposureWalk(std::uint64_t seed, int n) const;
  /// One step of the walk from `gain` with a standard normal variate `z`, clamped to the range.
  double stepExposure(double gain, double z) const;

  /// sigma(z) of the axial model, metres.
  double axialSigma(double z) const {
    return opt_.axial_a + opt_.axial_b * (z - opt_.axial_z0) * (z - opt_.axial_z0);
  }
  /// Depth after disparity quantisation at focal length f (pixels).
  double quantise(double z, double f) const {
    if (z <= 0.0) return z;
    const double fb = f * opt_.baseline_m;
    // floor(x + 0.5) = round(x) for the positive disparities here, and inlines.
    const double q = std::floor(fb / z * opt_.subpixel_steps + 0.5) / opt_.subpixel_steps;
    return q > 0.0 ? fb / q : 0.0;
  }
  double exposureGain() const { return gain_; }
  const SensorOptions& options() const { return opt_; }

 private:
  SensorOptions opt_;
  double gain_ = 1.0;
};

}  // namespace tessera::synth
