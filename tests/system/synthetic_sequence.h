#pragma once
// A short synthetic dynamic sequence for the System tests, generated once per test binary with
// datasets/synth (push-clear at 640x480: a person pushes a box stack while another stack moves).
#include <string>
#include <vector>

#include "datasets/tum_sequence.h"
#include "slam/core/trajectory.h"

namespace tessera::testing {

struct SyntheticSequence {
  std::string dir;
  std::vector<datasets::TumFrame> frames;
  core::Trajectory groundtruth;  ///< at the frames
  core::Trajectory prior;        ///< prior/drift-0.07.txt, same stamps
  core::Intrinsics K;
};

/// push-clear, `frames` frames at 640x480 (cached per frame count within the process).
const SyntheticSequence& pushClearSequence(int frames = 40);

}  // namespace tessera::testing
