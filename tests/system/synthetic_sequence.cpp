#include "synthetic_sequence.h"

#include <map>
#include <memory>

#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/tum_trajectory.h"
#include "tests/testing/test_data.h"

namespace tessera::testing {

const SyntheticSequence& pushClearSequence(int frames) {
  static std::map<int, std::unique_ptr<SyntheticSequence>> cache;
  auto& slot = cache[frames];
  if (slot) return *slot;
  synth::Scene scene = synth::makePreset("push-clear");
  // VGA, the resolution the method is designed for: at 320x240 input the dense solver has no
  // pyramid level averaged from a finer one and currently drifts on this sequence (docs/run.md).
  synth::GeneratorOptions opt;
  opt.out_dir = makeTempDir("system-push-clear");
  opt.frames = frames;
  synth::generateSequence(scene, opt);
  auto s = std::make_unique<SyntheticSequence>();
  s->dir = opt.out_dir;
  const datasets::TumSequence seq(s->dir);
  for (std::size_t i = 0; i < seq.size(); ++i) s->frames.push_back(seq.loadFrame(i));
  s->groundtruth = seq.groundTruthAtFrames();
  s->prior = datasets::readTumTrajectory(s->dir + "/prior/drift-0.07.txt");
  s->K = seq.intrinsics().K;
  slot = std::move(s);
  return *slot;
}

}  // namespace tessera::testing
