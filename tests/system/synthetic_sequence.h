#pragma once
// A short synthetic dynamic sequence for the System tests, generated once per test binary with
// datasets/synth (push-clear at 640x480: a person pushes a box stack while another stack moves;
// other presets and sizes on demand).
#include <opencv2/core.hpp>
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
  /// Ground-truth instance masks (CV_16UC1, 0 = static), one per frame.
  std::vector<cv::Mat> masks;
};

/// A preset's first `frames` frames at width x height (intrinsics scaled, field of view kept),
/// with its ground-truth masks (cached per arguments within the process).
const SyntheticSequence& syntheticSequence(const std::string& preset, int frames, int width,
                                           int height);

/// push-clear, `frames` frames at 640x480.
const SyntheticSequence& pushClearSequence(int frames = 40);

}  // namespace tessera::testing
