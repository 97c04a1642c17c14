#pragma once
// The image pyramid of one RGB-D frame for the dense solver (stage 5): grey intensity, depth
// and their gradients per level, with the level intrinsics. Built once per frame so that frame
// t's pyramid is the reference of frame t+1 without rebuilding.
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/intrinsics.h"
#include "slam/track/track_options.h"

namespace tessera::track {

struct PyramidLevel {
  cv::Mat grey;   ///< CV_32FC1 intensity in [0, 1] (ITU-R 601 luma of the colour image)
  cv::Mat depth;  ///< CV_32FC1, metres; 0 = invalid (NaN, inf, <= 0 and out-of-range input)
  /// Central-difference gradients per level pixel (one-sided at borders; depth gradients are 0
  /// where no valid neighbour pair exists or across a depth discontinuity).
  cv::Mat grey_dx, grey_dy, depth_dx, depth_dy;
  core::Intrinsics K;  ///< of this level (Intrinsics::scaled: pixel-centre convention)
  int valid = 0;       ///< pixels with valid depth
  /// The intensity exists only where the depth does (a rendered model view, buildLevel): the
  /// photometric residual then needs the same four valid depth samples as the geometric one.
  bool grey_needs_depth = false;
  /// Multiplies this frame's intensities in every photometric residual against the previous
  /// frame (exposure_gain.h; 1 = none). A rendered model (grey_needs_depth) as the reference
  /// ignores it: its colours average many frames' exposures.
  float exposure_gain = 1.0f;
  /// Multiplies the options' intensity and depth sigmas in the pre-weights of this level's
  /// pixels (finestNoiseScale for a frame reduced by k x k blocks, the same on every level; 1
  /// for a rendered model view, buildLevel).
  float noise_scale = 1.0f;
};

/// Bilinear sample of a CV_32FC1 level image at (u0 + a, v0 + b), 0 <= a, b < 1; (u0 + 1, v0 + 1)
/// must be inside the image.
inline float sampleBilinear(const cv::Mat& m, int u0, int v0, float a, float b) {
  const float* p0 = m.ptr<float>(v0) + u0;
  const float* p1 = m.ptr<float>(v0 + 1) + u0;
  return (1 - b) * ((1 - a) * p0[0] + a * p0[1]) + b * ((1 - a) * p1[0] + a * p1[1]);
}

/// One level from its grey (CV_32FC1 in [0, 1]) and depth (CV_32FC1 metres, 0 = invalid) images
/// with the gradients of FramePyramid's levels: a rendered model view (slam/map) becomes a
/// reference the dense residuals can warp into (grey_needs_depth set). Throws core::ParameterError
/// on wrong types or sizes that disagree with each other or with K.
PyramidLevel buildLevel(const cv::Mat& grey, const cv::Mat& depth, const core::Intrinsics& K,
                        const TrackOptions& o);

/// The block size k of the one reduction from the input to the finest level: the largest k with
/// width / k >= finest_width (1 when the input is narrower), so that the finest level is between
/// finest_width and twice it, and never below 8x6 pixels. Why not halvings while wider than
/// finest_width: they put the finest level anywhere in (finest_width / 2, finest_width] (960 ->
/// 240, 848 -> 212 wide), and the solver's per-pixel terms, tuned at 320x240, lose there
/// (docs/track.md, "Session 16": overtake rendered at 960x720, ATE 1.10 -> 3.06 cm at 240 px).
int finestReduction(int width, int height, int finest_width);

/// The pre-weights' noise scale of a frame reduced by k x k blocks: min(1, (o.noise_reference_block
/// / k)^o.noise_scale_exponent), 1 at the reference reduction and for narrower inputs
/// (TrackOptions::noise_scale_exponent says why).
double finestNoiseScale(int k, const TrackOptions& o);

class FramePyramid {
 public:
  /// `bgr` CV_8UC3 (OpenCV BGR order) or CV_8UC1 grey; `depth` CV_32FC1 metres (0/NaN/inf
  /// invalid), same size as `bgr` and K. The input is reduced once by k x k blocks,
  /// k = finestReduction(width, height, o.finest_width); level 0 is the finest, then
  /// o.pyramid_levels - 1 further halvings. Throws
  /// core::ParameterError on wrong types, sizes that disagree, or a pyramid that would end below
  /// 8x6 pixels.
  static FramePyramid build(const cv::Mat& bgr, const cv::Mat& depth, const core::Intrinsics& K,
                            const TrackOptions& o);

  int levels() const { return static_cast<int>(levels_.size()); }
  /// 0 = finest.
  const PyramidLevel& level(int l) const { return levels_.at(static_cast<size_t>(l)); }
  /// Size and intrinsics of the input the pyramid was built from (the segmentation's size).
  cv::Size inputSize() const { return input_size_; }
  const core::Intrinsics& inputIntrinsics() const { return input_K_; }
  /// Input pixels per pixel of level l along each axis (k 2^l).
  int inputScale(int l = 0) const { return input_scale_ << l; }
  bool empty() const { return levels_.empty(); }
  /// The level the Gauss-Newton alignment uses: level(l) when TrackOptions::depth_smooth_radius
  /// is 0; else the same grey images with the finest depth denoised by smoothDepthPairs
  /// (depth_smoothing.h says why) and every coarser depth reduced from it. The same pixels are
  /// valid in both, in the same order, so per-pixel results of the two index alike. Everything
  /// that judges residuals against the sensor noise (the gamma step's evidence, the labels)
  /// uses level(l): its noise model and thresholds are the raw sensor's.
  const PyramidLevel& alignmentLevel(int l) const {
    return alignment_.empty() ? level(l) : alignment_.at(static_cast<size_t>(l));
  }
  /// Sets PyramidLevel::exposure_gain on every level.
  void setExposureGain(double gain) {
    for (PyramidLevel& L : levels_) L.exposure_gain = static_cast<float>(gain);
    for (PyramidLevel& L : alignment_) L.exposure_gain = static_cast<float>(gain);
  }

 private:
  std::vector<PyramidLevel> levels_;
  std::vector<PyramidLevel> alignment_;  // empty: the alignment uses levels_
  cv::Size input_size_;
  core::Intrinsics input_K_;
  int input_scale_ = 1;
};

}  // namespace tessera::track
