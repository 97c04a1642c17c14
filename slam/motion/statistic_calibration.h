#pragma once
// Online calibration of stage 4's chi-square statistics against the sensor.
//
// Every test of stage 4 (an edge's f, a union's group f, the history's and the long baseline's
// pair statistics) is a chi-square with 6 dof when the two planes move together AND the
// keypoint, plane and dense covariances are right. The covariances come from a sensor model
// (depth noise, ORB localisation); on a real sensor they are too small (7-Scenes' Kinect v1:
// depth not registered to colour, rolling shutter, lens distortion), and a static kitchen's
// adjacent planes then give f with a 10 % quantile of 6.5 instead of 2.2 and a median of 27.7
// instead of 5.35: 57 % of its edges fail the 23.4 merge test and the static scene falls into
// ~5 bodies per frame. On the renders, whose noise the model describes, the 10 % quantile is
// 2.2-4.1.
//
// The calibration divides each statistic by its scale s >= 1, estimated from the statistic's
// raw values over the last `frames` frames, taken from the pairs that the frame MERGED (b >
// merge_threshold under the scales of the time). Pairs within one body (static or moving: a
// moving box's faces are one body too) are chi-square whatever moves; pairs across bodies
// would bias any estimate upwards, and where every edge in view straddles a mover (a stack
// seen face-on against the wall) no quantile of all pairs is a within-body value (measured: a
// synthetic preset's scale rose to 5 and merged its movers). Merged pairs are within-body
// pairs but for the odd mover that passed the test, and such a pair sits at the top of the
// merged values, far from the low quantile used.
//
// The merged values are truncated: a pair merges only below T = mergeLimit x s (23.4 s), so
// their plain quantile underestimates k, the factor by which the model's variances are too
// small, whenever s < k (s = 1, k = 4: only values below 5.9 of the chi-square are seen). The
// estimate therefore models the truncation: with Q the q-quantile of the pooled values, each
// with the limit T_j of its frame, s is the k at which the truncated model puts the same share
// q of the pool below Q, mean_j [F(min(Q, T_j) / k) / F(T_j / k)] = q (F the chi-square(6)
// CDF; bisection in log k), and s = 1 where even k = 1 puts no more than q below Q. A model
// that is right (or too cautious) is left as it is. Without merged pairs (every pair in view
// moving apart) the pool runs dry and s returns to 1 after `frames` frames.

// Each statistic has its own scale, because its covariances are assembled differently (one
// frame pair; a decayed sum over a track; a direct comparison 10 frames apart).
#include <deque>
#include <vector>

#include "slam/motion/multimotion_options.h"

namespace tessera::motion {

/// The divisors of one frame's statistics (1 = as the model says).
struct StatisticScales {
  double frame = 1.0;     ///< per-frame f (motionDiscrepancy, groupDiscrepancy)
  double history = 1.0;   ///< RelativeMotionHistory::statistic of the history
  double baseline = 1.0;  ///< RelativeMotionHistory::statistic of the long baseline
};

/// One frame's raw (unscaled) values of the three statistics, as segmentMultimotion measured
/// them, for the E_p edges it merged whose planes are both measured: f at the planes' own
/// motions (the first b-step), and each pair test's statistic where it has one (> 0).
struct StatisticSamples {
  std::vector<double> frame, history, baseline;
};

/// The chi-square CDF for an even number of degrees of freedom (closed form); 0 for x <= 0.
double chiSquareCdfEvenDof(int dof, double x);
/// Its quantile function (bisection to 1e-12 relative). Both throw core::ParameterError for odd
/// or non-positive dof; the quantile also for q outside (0, 1).
double chiSquareQuantileEvenDof(int dof, double q);

class StatisticCalibration {
 public:
  /// `frames`: window (frames whose values are pooled; 0 = off, every scale 1). `quantile`: q
  /// in (0, 0.5]. `min_samples`: a scale stays 1 until its pool holds this many values.
  /// `merge_limit`: the largest scaled statistic that merges (mergeLimit of the options).
  /// Throws core::ParameterError for invalid arguments.
  StatisticCalibration(int frames, double quantile, int min_samples, double merge_limit);
  /// From the options: calibration_frames, calibration_quantile, calibration_min_samples and
  /// their mergeLimit.
  explicit StatisticCalibration(const MultimotionOptions& options);

  /// The scales for the next frame (from the frames pushed so far).
  StatisticScales scales() const { return scales_; }
  /// Adds one frame's values (the oldest frame leaves the window) and updates the scales.
  void push(StatisticSamples samples);

 private:
  int frames_;
  double quantile_;
  int min_samples_;
  double merge_limit_;
  struct Frame {
    StatisticSamples samples;
    StatisticScales limits;  ///< merge_limit x the scales the frame was solved with
  };
  std::deque<Frame> window_;
  StatisticScales scales_;
};

}  // namespace tessera::motion
