#pragma once
// The R term of stage 5 (eq. 7) on one pyramid level: the current frame's valid pixels with
// their pre-weights, warped into the previous frame by T_prev_cur, giving a photometric residual
// r_I = I_prev(W(x)) - I_cur(x) and a geometric one r_D = D_prev(W(x)) - [T p]_z, and the
// Gauss-Newton normal equations of the IRLS step on a left perturbation T <- exp(delta) T.
//
// Every pass runs over a fixed number of pixel stripes, each with its own accumulator, reduced in
// stripe order afterwards: the sums are bitwise identical for any thread count.
#include <cmath>
#include <opencv2/core.hpp>
#include <opencv2/core/utility.hpp>
#include <optional>
#include <vector>

#include "slam/core/se3.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::track {

/// The valid pixels of the current frame on one level (structure of arrays).
struct LevelPixels {
  std::vector<float> x, y, z;  ///< back-projected point, current camera frame, m
  std::vector<float> intensity;
  std::vector<float> w_I, w_D;  ///< pre-weights, 1/intensity and 1/m
  /// Factors >= 1 that undo the temporal part of the pre-weights: the gamma step judges the
  /// residuals against the sensor noise alone (a temporal down-weighting would cap exactly the
  /// residuals of moving things at ~1 sigma and hide them).
  std::vector<float> evidence_I, evidence_D;
  std::vector<int> segment;  ///< segment of the current frame, -1 = none
  int size() const { return static_cast<int>(z.size()); }
};

/// Collects the level's valid pixels. `labels` is the segment image resampled to the level
/// (CV_32SC1) or empty (every pixel segment -1). With `require_segment`, pixels without a
/// segment are left out (they have no gamma).
LevelPixels collectPixels(const PyramidLevel& prev, const PyramidLevel& cur, const cv::Mat& labels,
                          bool require_segment, const TrackOptions& o);

/// Weighted residuals of every pixel at T: alpha_I w_I r_I and w_D r_D, NaN where the residual
/// does not exist (warped outside the previous image, behind the camera, no valid depth there).
struct Residuals {
  std::vector<float> photometric, geometric;
};
void computeResiduals(const LevelPixels& px, const PyramidLevel& prev, const core::SE3& T,
                      const TrackOptions& o, Residuals& out);

/// Residuals of every pixel whose segment has a motion in `T_of_segment` (indexed by segment;
/// pixels of segments without one, or without a segment, get NaN): one pass for per-segment
/// motion hypotheses (the likelihood-ratio evidence of the gamma step).
void computeSegmentResiduals(const LevelPixels& px, const PyramidLevel& prev,
                             const std::vector<std::optional<core::SE3>>& T_of_segment,
                             const TrackOptions& o, Residuals& out);

/// Normal equations of the IRLS step at T with Cauchy scale c and per-pixel weights gamma
/// (per segment; pixels with segment -1 weigh 1): energy E ~ E0 + g' delta + delta' H delta / 2,
/// with E = (1/N) sum_p gamma [F(rho_I) + F(rho_D)], N = px.size().
struct NormalEquations {
  core::Mat6 H = core::Mat6::Zero();
  core::Vec6 g = core::Vec6::Zero();
  int residual_pixels = 0;  ///< pixels with at least one residual
};
/// With `residuals`, also stores the weighted residuals at T there (as computeResiduals).
NormalEquations normalEquations(const LevelPixels& px, const PyramidLevel& prev, const core::SE3& T,
                                double c, const std::vector<double>& gamma, const TrackOptions& o,
                                Residuals* residuals = nullptr);

/// One segment's own Gauss-Newton system (its pixels only, no gamma) at the motion its pixels
/// are warped with: delta = -H^-1 g is the left perturbation exp(delta) T that best aligns the
/// segment alone; s2 = wrr / w is its robust residual variance (weighted units), so H / s2 is
/// the information of that motion in chi-square units.
struct SegmentNormalEquations {
  core::Mat6 H = core::Mat6::Zero();
  core::Vec6 g = core::Vec6::Zero();
  double wrr = 0, w = 0;  ///< sums of IRLS weight x residual^2 and of IRLS weights
  int residuals = 0;      ///< photometric + geometric residuals
};
/// For segments 0 .. T_of_segment.size() - 1 (pixels of other segments are skipped), segment i
/// warped with T_of_segment[i] under the Cauchy scale c[i]. Same bits for any thread count.
std::vector<SegmentNormalEquations> segmentNormalEquations(
    const LevelPixels& px, const PyramidLevel& prev, const std::vector<core::SE3>& T_of_segment,
    const std::vector<double>& c, const TrackOptions& o);

/// The segment label image (the pyramid's input size) sampled at the pixel centres of level l
/// (the input pixel under each centre: level pixels are blocks of inputScale(l) input pixels).
cv::Mat resampleLabels(const cv::Mat& labels, const FramePyramid& pyramid, int l);

/// Every pixel pass runs over this many fixed stripes (independent of the thread count), each
/// with its own accumulators, reduced in stripe order: the same bits for any thread count.
constexpr int kStripes = 16;

/// Passes over fewer pixels than this run their stripes on the calling thread: handing the
/// stripes to a second thread costs a wake-up (tens of microseconds) that a few thousand pixels
/// of work do not repay (the pyramid's two coarsest levels, 40x30 and 20x15 at QVGA).
constexpr long long kMinParallelPixels = 4096;

/// body(stripe, begin, end) for the kStripes consecutive ranges of [0, n), in parallel when the
/// pass covers at least kMinParallelPixels (n units of `pixels_per_unit` pixels each: 1 for a
/// pixel list, the width for image rows). The stripes are the same either way, so are the bits.
template <typename Body>
void forEachStripe(int n, Body body, int pixels_per_unit = 1) {
  auto run = [&](const cv::Range& r) {
    for (int s = r.start; s < r.end; ++s) {
      const int begin = static_cast<int>(static_cast<long long>(n) * s / kStripes);
      const int end = static_cast<int>(static_cast<long long>(n) * (s + 1) / kStripes);
      body(s, begin, end);
    }
  };
  if (static_cast<long long>(n) * pixels_per_unit < kMinParallelPixels) {
    run(cv::Range(0, kStripes));
  } else {
    cv::parallel_for_(cv::Range(0, kStripes), run);
  }
}

/// Floor of the Cauchy scale, in units of the weighted residuals (sigmas): exact synthetic data
/// would otherwise give c = 0.
constexpr double kMinCauchyScale = 1e-3;

/// The Cauchy scale of a set of residuals, StaticFusion's rule: cauchy_c_factor times the mean
/// |r| over every photometric and geometric residual that exists, at least kMinCauchyScale.
double cauchyScaleOf(const Residuals& r, const TrackOptions& o);

/// Cauchy F(r) = c^2/2 log(1 + (r/c)^2).
inline double cauchy(double r, double c) {
  const double q = r / c;
  return 0.5 * c * c * std::log1p(q * q);
}

/// F(r1) + F(r2) with one logarithm, c^2/2 log((1 + (r1/c)^2) (1 + (r2/c)^2)); a NaN residual
/// adds nothing: one log of the product is a third of two log1p calls. log(1 + x) instead of
/// log1p(x) errs by ~1e-16 c^2 absolute, far below the sums it feeds. (The solver's per-pixel
/// sums go further: cauchyFactor below, one logarithm per segment.)
inline double cauchyPair(double r1, double r2, double c) {
  const double q1 = std::isnan(r1) ? 0.0 : r1 / c;
  const double q2 = std::isnan(r2) ? 0.0 : r2 / c;
  return 0.5 * c * c * std::log((1.0 + q1 * q1) * (1.0 + q2 * q2));
}

/// The argument of cauchyPair's logarithm, (1 + (r1/c)^2) (1 + (r2/c)^2) with inv_c = 1/c; a
/// NaN residual contributes 1. Sums of these costs go through a LogSum (log_sum.h): their value
/// times c^2/2 is the sum of cauchyPair.
inline double cauchyFactor(float r1, float r2, double inv_c) {
  const double q1 = std::isnan(r1) ? 0.0 : r1 * inv_c;
  const double q2 = std::isnan(r2) ? 0.0 : r2 * inv_c;
  return (1.0 + q1 * q1) * (1.0 + q2 * q2);
}

}  // namespace tessera::track
