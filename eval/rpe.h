#pragma once
// Relative pose error (RPE): TUM evaluate_rpe.py and evo_rpe conventions.
#include <string>

#include "eval/ate.h"
#include "eval/statistics.h"
#include "slam/core/trajectory.h"

namespace tessera::eval {

enum class DeltaUnit { kSeconds, kFrames, kMetres, kRadians, kDegrees };
/// Parses "s", "f", "m", "rad", "deg"; throws core::ParameterError otherwise.
DeltaUnit parseDeltaUnit(const std::string& s);

struct RpeOptions {
  Mode mode = Mode::kTum;
  double delta = 1.0;
  DeltaUnit unit = DeltaUnit::kSeconds;
  /// TUM mode: every ordered pair (i, j) of estimate poses instead of the fixed delta (the
  /// script's default without --fixed_delta). We never subsample; the script does above 10000.
  /// evo mode: all overlapping pairs (i, i + delta) instead of consecutive non-overlapping ones.
  bool all_pairs = false;
  double offset = 0.0;  ///< seconds added to the estimate's stamps
  double scale = 1.0;   ///< estimate's relative translations are multiplied by this
  /// evo mode only: maximum |dt| for synchronising the trajectories.
  double max_difference = 0.01;
};

struct RpePair {
  std::size_t est_i, est_j, gt_i, gt_j;
  double trans;  ///< metres
  double rot;    ///< radians
};

struct RpeResult {
  std::vector<RpePair> pairs;
  ErrorStatistics trans;  ///< metres
  ErrorStatistics rot;    ///< DEGREES (the unit the TUM script prints)
};

/// TUM mode follows evaluate_rpe.py --fixed_delta line by line (its find_closest_index, its
/// 2 x median ground-truth interval gate, E = dEst * dGT^-1). evo mode synchronises first and
/// uses E = dGT^-1 * dEst; units f and m only. Throws core::ComputeError when the stamps do
/// not overlap or fewer than 2 pairs remain (the script's own conditions).
RpeResult computeRpe(const core::Trajectory& gt, const core::Trajectory& est,
                     const RpeOptions& opt = {});

/// evaluate_rpe.py's find_closest_index: a bisection that keeps the best element visited.
/// Returns the nearest element of sorted `v`; on exact ties, the one the bisection saw first.
std::size_t tumFindClosestIndex(const std::vector<double>& v, double t);

}  // namespace tessera::eval
