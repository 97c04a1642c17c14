// `tessera augment SEQ_DIR --out DIR [--objects N] [--person] [--seed S] [--scene FILE.yaml]
// [--frames N]`: moving planar box stacks rendered into a real sequence with ground truth.
#include <cstdio>
#include <memory>

#include "datasets/synth/augment.h"
#include "experiments/cli.h"

namespace tessera::experiments {

void registerAugmentCommand(CLI::App& app) {
  auto a = std::make_shared<synth::AugmentOptions>();
  CLI::App* c = app.add_subcommand(
      "augment", "Render moving planar box stacks into a real TUM-layout sequence (synth layout)");
  c->add_option("sequence", a->sequence_dir, "real sequence folder with ground truth")->required();
  c->add_option("--out", a->out_dir, "output folder")->required();
  c->add_option("--objects", a->objects, "number of moving box stacks (default 2)")
      ->check(CLI::NonNegativeNumber);
  c->add_flag("--person", a->person, "add a walking person");
  c->add_option("--seed", a->seed, "seed of sizes, paths and noise (default 1)");
  c->add_option("--scene", a->scene_file, "scene YAML whose objects and people are used");
  c->add_option("--frames", a->frames, "use only the first N frames (default: all)")
      ->check(CLI::NonNegativeNumber);
  c->callback([a] {
    const synth::AugmentResult r = synth::augmentSequence(*a);
    std::printf("augment %s: %d frames, dynamic share of valid pixels mean %.1f %% max %.1f %%, "
                "written to %s\n",
                a->sequence_dir.c_str(), r.frames, 100.0 * r.dynamic_share_mean,
                100.0 * r.dynamic_share_max, r.out_dir.c_str());
  });
}

}  // namespace tessera::experiments
