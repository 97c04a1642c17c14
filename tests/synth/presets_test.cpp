#include "datasets/synth/presets.h"

#include <gtest/gtest.h>

#include <set>

#include "datasets/synth/generator.h"
#include "datasets/synth/plausibility.h"
#include "datasets/synth/scene_model.h"
#include "slam/core/error.h"
#include "slam/render/renderer.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

TEST(Presets, AtLeastElevenWithNamesAndDescriptions) {
  const auto& list = presetList();
  EXPECT_GE(list.size(), 11u);
  std::set<std::string> names;
  for (const PresetInfo& p : list) {
    EXPECT_TRUE(names.insert(p.name).second) << p.name;
    EXPECT_GT(p.description.size(), 20u) << p.name;
    EXPECT_EQ(p.description.find('\n'), std::string::npos) << p.name;
    const Scene s = makePreset(p.name);
    EXPECT_EQ(s.name, p.name);
    EXPECT_EQ(s.width, 640);
    EXPECT_NO_THROW(validateScene(s));
  }
  EXPECT_THROW(makePreset("nope"), core::ParameterError);
}

TEST(Presets, ArePhysicallyPlausible) {
  for (const PresetInfo& p : presetList()) {
    const auto problems = checkPlausibility(makePreset(p.name));
    EXPECT_TRUE(problems.empty()) << p.name << ": " << (problems.empty() ? "" : problems.front());
  }
}

/// Fraction of pixels showing moving things, sampled at 1 Hz over the whole preset.
std::vector<double> dynamicShares(const std::string& name, render::Renderer& renderer) {
  Scene s = makePreset(name);
  resizeScene(s, 80, 60);
  const SceneModel model(s, 2);
  std::vector<render::MeshInstance> inst;
  std::vector<double> shares;
  for (double t = 0.0; t < s.duration; t += 1.0) {
    model.instancesAt(t, inst);
    const render::RenderOutput out = renderer.render(inst, model.cameraPose(t), model.intrinsics());
    shares.push_back(cv::countNonZero(out.instance) / static_cast<double>(out.instance.total()));
  }
  return shares;
}

TEST(Presets, DynamicPresetsShowMovingThingsAndSomeFillMostOfTheView) {
  render::Renderer renderer;
  int above_half = 0;
  for (const PresetInfo& p : presetList()) {
    const std::vector<double> shares = dynamicShares(p.name, renderer);
    const double mx = *std::max_element(shares.begin(), shares.end());
    if (p.name == "static") {
      EXPECT_EQ(mx, 0.0);
      continue;
    }
    const auto seen =
        std::count_if(shares.begin(), shares.end(), [](double x) { return x > 0.01; });
    EXPECT_GE(seen, static_cast<long>(shares.size() / 3)) << p.name << " shows too little motion";
    above_half += mx > 0.5;
  }
  EXPECT_GE(above_half, 3);
}

TEST(Presets, EveryPresetGenerates) {
  for (const PresetInfo& p : presetList()) {
    Scene s = makePreset(p.name);
    resizeScene(s, 80, 60);
    GeneratorOptions opt;
    opt.out_dir = tessera::testing::makeTempDir("synth-preset");
    opt.frames = 10;
    const GenerationResult r = generateSequence(s, opt);
    EXPECT_EQ(r.frames, 10) << p.name;
    EXPECT_EQ(r.dynamic_share.size(), 10u) << p.name;
  }
}

}  // namespace
}  // namespace tessera::synth
