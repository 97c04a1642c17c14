#pragma once
// Which ground-truth objects are moving at a given stamp, from their pose trajectories
// (`objects/<id>.txt` of a synthetic or augmented sequence). The static/dynamic IoU's default
// ground truth calls every object instance dynamic (docs/labels.md); EVALUATION.md's wording,
// "dynamic = any moving object or person", also admits the stricter reading that an object
// standing still in a frame is static there. No frame-to-frame method can see that a box which
// has not moved yet is movable, so both readings are reported (docs/evaluation.md, "moving").
#include <map>
#include <vector>

#include "slam/core/trajectory.h"

namespace tessera::eval {

struct ObjectMotionOptions {
  /// Max |dt| (s) between the frame stamp and the object's nearest pose sample (TUM
  /// associate.py's 0.02 s, as the other stamp matches).
  double max_difference = 0.02;
  /// An object moves at a sample when its pose changed from the previous sample or to the next
  /// one by more than either threshold. 0.5 mm per sample is 1.5 cm/s at 30 Hz, below what a
  /// frame-to-frame method resolves; 0.05 deg the same for rotation. Objects standing still have
  /// exactly repeated poses in synthetic ground truth, so the thresholds only matter for noisy
  /// (measured) object trajectories.
  double min_translation = 5e-4;
  double min_rotation_deg = 0.05;
};

/// Ids of `objects` (id -> object-to-world trajectory) that stand still at `stamp`: the nearest
/// pose sample lies within max_difference and neither neighbouring step exceeds the thresholds.
/// An object without a sample near the stamp is not listed (it counts as dynamic, the default
/// rule); so are ids without a trajectory (people: never rigid, always dynamic). Ascending.
std::vector<int> restingObjects(const std::map<int, core::Trajectory>& objects, double stamp,
                                const ObjectMotionOptions& opt = {});

}  // namespace tessera::eval
