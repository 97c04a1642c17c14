#pragma once
// Absolute trajectory error (ATE): TUM evaluate_ate.py and evo_ape conventions.
#include <string>

#include "eval/association.h"
#include "eval/alignment.h"
#include "eval/statistics.h"
#include "slam/core/trajectory.h"

namespace tessera::eval {

enum class Mode { kTum, kEvo };
enum class AlignMode { kSE3, kSim3, kNone };

/// Parses "tum"/"evo" and "se3"/"sim3"/"none"; throws core::ParameterError otherwise.
Mode parseMode(const std::string& s);
AlignMode parseAlignMode(const std::string& s);

struct AteOptions {
  Mode mode = Mode::kTum;
  AlignMode align = AlignMode::kSE3;
  /// Maximum |dt| for associating stamps; negative = the mode's default (0.02 TUM, 0.01 evo).
  double max_difference = -1.0;
  double offset = 0.0;  ///< seconds added to the estimate's stamps
  double scale = 1.0;   ///< estimate positions are multiplied by this before alignment
};

struct AteResult {
  IndexPairs pairs;               ///< (ground-truth index, estimate index)
  std::vector<double> errors;     ///< per pair, metres
  Alignment alignment;            ///< maps (scaled) estimate positions onto ground truth
  ErrorStatistics stats;
};

/// ATE of `est` against `gt`. Throws core::ComputeError when fewer than 1 pair associates
/// (or 3 for a rotation alignment to be meaningful).
AteResult computeAte(const core::Trajectory& gt, const core::Trajectory& est,
                     const AteOptions& opt = {});

/// The estimate with the alignment (and scale) applied to every pose: positions AND
/// orientations, so the file can be viewed against the ground truth.
core::Trajectory alignedTrajectory(const core::Trajectory& est, const AteResult& r,
                                   double scale = 1.0);

}  // namespace tessera::eval
