#pragma once
// A wheel-odometry-like camera motion prior: ground truth plus drift. The paper's prior is
// "ground truth plus synthetic drift of about 7 cm/s"; sweeps go from 0 to 30 cm/s.
#include <cstdint>

#include "slam/core/trajectory.h"

namespace tessera::datasets {

/// Rotation drift per unit of translation drift used when drift_rot is not given: 0.1 rad per
/// metre, i.e. 0.4 deg/s at the paper's 7 cm/s. The paper prints "0.4 rad/s", which would be
/// 23 deg/s, far beyond any wheel odometry and larger than its own RPE table allows; we read it
/// as 0.4 deg/s (0.007 rad/s) and round the ratio to 0.1 rad/m.
constexpr double kDefaultRotPerTrans = 0.1;

struct DriftOptions {
  /// Target translational drift, m/s: the RMSE of the translational RPE over 1 s (TUM rule) of
  /// the prior against the ground truth. 0.07 is the paper's value.
  double drift_trans = 0.07;
  /// Target rotational drift, rad/s (RMSE of the rotational RPE over 1 s). Negative: use
  /// kDefaultRotPerTrans * drift_trans.
  double drift_rot = -1.0;
  /// Seed of the noise; the same seed gives the same prior bit for bit.
  std::uint64_t seed = 1;
  /// Share of the error variance carried by the slowly varying bias rather than white noise.
  /// Wheel odometry errors are dominated by systematic terms (wheel radius, slip on a turn), so
  /// most of the drift is correlated over seconds; 0.8 keeps some frame-to-frame jitter.
  double bias_share = 0.8;
  /// Correlation time of the bias random walk, s (a random walk with weak mean reversion, so the
  /// drift per second stays near the target over long sequences instead of growing without
  /// bound). 10 s: a slip or a turn biases odometry for seconds, not minutes.
  double bias_time = 10.0;
  /// Re-scalings of the noise to hit the target RPE; the first pass is already close (the noise
  /// is normalised to unit drift per second), a few more make it exact to < 1 %.
  int calibration_iterations = 6;
};

struct DriftingPrior {
  core::Trajectory prior;   ///< same stamps as the ground truth, starts at its first pose
  double rpe_trans = 0.0;   ///< measured RPE(1 s) translational RMSE, m/s (0 if not measurable)
  double rpe_rot = 0.0;     ///< measured RPE(1 s) rotational RMSE, rad/s
  bool calibrated = false;  ///< false when the trajectory is too short for a 1 s RPE
};

/// Generates the prior: per step the ground-truth relative motion dT_i = GT_{i-1}^-1 GT_i is
/// perturbed in its body frame, dT'_i = dT_i exp(e_i dt_i), with e_i = b_i + w_i (bias random
/// walk b, white noise w, both 6-D twists [v; w]), and accumulated from GT_0. The noise is then
/// scaled so the measured RPE matches the targets. Throws core::ParameterError on negative
/// targets, core::InputError-free: any valid trajectory with >= 1 pose works.
DriftingPrior makeDriftingPrior(const core::Trajectory& gt, const DriftOptions& opt = {});

}  // namespace tessera::datasets
