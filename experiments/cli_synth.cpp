// `tessera synth`: synthetic dynamic planar RGB-D sequences with complete ground truth.
//   tessera synth --list
//   tessera synth --preset push-clear --out DIR [--frames N] [--seed S] [--width W --height H]
//   tessera synth --scene FILE.yaml --out DIR
//   tessera synth --preset push-clear --dump-scene FILE.yaml   (a preset as an editable file)
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "datasets/synth/generator.h"
#include "datasets/synth/plausibility.h"
#include "datasets/synth/presets.h"
#include "datasets/synth/scene_yaml.h"
#include "experiments/cli.h"
#include "slam/core/error.h"
#include "slam/core/progress.h"

namespace tessera::experiments {

namespace {

struct SynthArgs {
  std::string preset, scene_file, out, dump;
  bool list = false, check = false;
  int frames = 0, threads = 0;
  std::optional<std::uint64_t> seed;
  std::optional<int> width, height;
};

void listPresets() {
  for (const synth::PresetInfo& p : synth::presetList()) {
    const synth::Scene s = synth::makePreset(p.name);
    std::printf("%-18s %5.0f s  %s\n", p.name.c_str(), s.duration, p.description.c_str());
  }
}

synth::Scene loadScene(const SynthArgs& a) {
  if (a.preset.empty() == a.scene_file.empty()) {
    throw core::ParameterError("synth: give exactly one of --preset NAME and --scene FILE.yaml");
  }
  synth::Scene s =
      a.preset.empty() ? synth::loadSceneYaml(a.scene_file) : synth::makePreset(a.preset);
  if (a.seed) s.seed = *a.seed;
  if (a.width || a.height) {
    if (!a.width || !a.height)
      throw core::ParameterError("synth: give --width and --height together");
    synth::resizeScene(s, *a.width, *a.height);
  }
  synth::validateScene(s);
  return s;
}

void runSynth(const SynthArgs& a) {
  if (a.list) {
    listPresets();
    return;
  }
  const synth::Scene scene = loadScene(a);
  if (a.check) {
    const auto problems = synth::checkPlausibility(scene);
    for (const std::string& p : problems) std::printf("%s: %s\n", scene.name.c_str(), p.c_str());
    std::printf("%s: %zu plausibility problem(s)\n", scene.name.c_str(), problems.size());
    if (!problems.empty())
      throw core::ComputeError("synth: scene '" + scene.name + "' is not plausible");
    if (a.out.empty() && a.dump.empty()) return;
  }
  if (!a.dump.empty()) {
    synth::saveSceneYaml(a.dump, scene);
    std::printf("scene '%s' written to %s\n", scene.name.c_str(), a.dump.c_str());
    if (a.out.empty()) return;
  }
  if (a.out.empty()) throw core::ParameterError("synth: --out DIR is required to generate");
  synth::GeneratorOptions opt;
  opt.out_dir = a.out;
  opt.frames = a.frames;
  opt.threads = a.threads;
  const int total =
      a.frames > 0 ? std::min(a.frames, synth::frameCount(scene)) : synth::frameCount(scene);
  core::ProgressReporter progress("synth " + scene.name, static_cast<std::size_t>(total));
  opt.progress = [&progress](std::size_t done, std::size_t) { progress.update(done); };
  const synth::GenerationResult r = synth::generateSequence(scene, opt);
  progress.finish();
  std::printf(
      "synth %s: %d frames %dx%d, dynamic share of valid pixels mean %.1f %% max %.1f %%, "
      "%.1f fps (set-up %.1f s), written to %s\n",
      scene.name.c_str(), r.frames, scene.width, scene.height, 100.0 * r.dynamic_share_mean,
      100.0 * r.dynamic_share_max,
      r.seconds > r.setup_seconds ? r.frames / (r.seconds - r.setup_seconds) : 0.0, r.setup_seconds,
      r.out_dir.c_str());
}

}  // namespace

void registerSynthCommand(CLI::App& app) {
  auto a = std::make_shared<SynthArgs>();
  CLI::App* c = app.add_subcommand(
      "synth", "Synthetic dynamic planar RGB-D sequences with complete ground truth (TUM layout)");
  c->add_flag("--list", a->list, "list the presets with one-line descriptions");
  c->add_option("--preset", a->preset, "preset name (see --list)");
  c->add_option("--scene", a->scene_file, "scene file (YAML, docs/synth.md)");
  c->add_option("--out", a->out, "output folder");
  c->add_option("--frames", a->frames, "write only the first N frames (default: all)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--seed", a->seed, "override the scene seed (textures, noise, prior)");
  c->add_option("--width", a->width, "image width (intrinsics scaled, field of view kept)")
      ->check(CLI::PositiveNumber);
  c->add_option("--height", a->height, "image height")->check(CLI::PositiveNumber);
  c->add_option("--threads", a->threads, "worker threads (default: all cores; output identical)")
      ->check(CLI::NonNegativeNumber);
  c->add_option("--dump-scene", a->dump, "write the (preset) scene as an editable YAML file");
  c->add_flag("--check", a->check, "check physical plausibility (collisions, speeds) first");
  c->callback([a] { runSynth(*a); });
}

}  // namespace tessera::experiments
