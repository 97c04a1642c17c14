#pragma once
// Ground-truth object trajectories of a synthetic or augmented sequence: `objects/<id>.txt`, one
// TUM trajectory of object-to-world poses per object instance (docs/synth.md).
#include <map>
#include <string>

#include "slam/core/trajectory.h"

namespace tessera::datasets {

/// Reads every `<id>.txt` of `dir` (id a positive integer; other extensions are ignored).
/// Throws core::InputError naming the folder when it does not exist, or the file when its name
/// is not an id or its content is not a valid TUM trajectory.
std::map<int, core::Trajectory> readObjectTrajectories(const std::string& dir);

}  // namespace tessera::datasets
