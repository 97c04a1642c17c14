#include "synthetic_sequence.h"

#include <map>
#include <memory>
#include <tuple>

#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/tum_trajectory.h"
#include "eval/image_folder.h"
#include "eval/label_image.h"
#include "tests/testing/test_data.h"

namespace tessera::testing {

const SyntheticSequence& syntheticSequence(const std::string& preset, int frames, int width,
                                           int height) {
  static std::map<std::tuple<std::string, int, int, int>, std::unique_ptr<SyntheticSequence>> cache;
  auto& slot = cache[{preset, frames, width, height}];
  if (slot) return *slot;
  synth::Scene scene = synth::makePreset(preset);
  synth::resizeScene(scene, width, height);
  synth::GeneratorOptions opt;
  opt.out_dir = makeTempDir("system-" + preset);
  opt.frames = frames;
  synth::generateSequence(scene, opt);
  auto s = std::make_unique<SyntheticSequence>();
  s->dir = opt.out_dir;
  const datasets::TumSequence seq(s->dir);
  for (std::size_t i = 0; i < seq.size(); ++i) s->frames.push_back(seq.loadFrame(i));
  s->groundtruth = seq.groundTruthAtFrames();
  s->prior = datasets::readTumTrajectory(s->dir + "/prior/drift-0.07.txt");
  s->K = seq.intrinsics().K;
  // masks/<stamp>.png, one per frame: in stamp order they are the frames' order.
  for (const eval::ImageFile& f : eval::listPngFiles(s->dir + "/masks")) {
    s->masks.push_back(eval::readLabelImage(f.path, "mask"));
  }
  slot = std::move(s);
  return *slot;
}

const SyntheticSequence& pushClearSequence(int frames) {
  // VGA, the resolution the method is designed for: at 320x240 input the dense solver has no
  // pyramid level averaged from a finer one and currently drifts on this sequence (docs/run.md).
  return syntheticSequence("push-clear", frames, 640, 480);
}

}  // namespace tessera::testing
