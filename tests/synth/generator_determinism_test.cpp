// Same seed -> same bytes of every file, for any thread count; another seed -> other images;
// a scene written to YAML and read back generates the same bytes.
#include <gtest/gtest.h>

#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/synth/scene_yaml.h"
#include "synth_test_scene.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

std::map<std::string, std::string> generate(const Scene& s, int threads, int frames = 4) {
  const std::string dir = tessera::testing::makeTempDir("synth-det");
  GeneratorOptions opt;
  opt.out_dir = dir;
  opt.frames = frames;
  opt.threads = threads;
  generateSequence(s, opt);
  return testing::readTree(dir);
}

void expectSameBytes(const std::map<std::string, std::string>& a,
                     const std::map<std::string, std::string>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [name, content] : a) {
    ASSERT_TRUE(b.count(name)) << name;
    EXPECT_TRUE(content == b.at(name)) << name << " differs";
  }
}

TEST(GeneratorDeterminism, SameSeedSameBytesForAnyThreadCount) {
  const Scene s = testing::smallScene();  // sensor model on: noise, holes, exposure
  const auto one = generate(s, 1);
  const auto two = generate(s, 2);
  const auto again = generate(s, 2);
  // rgb, depth, masks, surfaces (4 x 4), 2 lists, groundtruth, 2 objects, prior, intrinsics,
  // scene.json, scene.yaml.
  EXPECT_EQ(one.size(), 16u + 2u + 1u + 2u + 1u + 1u + 2u);
  expectSameBytes(one, two);
  expectSameBytes(two, again);
}

TEST(GeneratorDeterminism, DifferentSeedDiffers) {
  Scene s = testing::smallScene();
  const auto a = generate(s, 2, 2);
  s.seed = 8;
  const auto b = generate(s, 2, 2);
  std::size_t rgb_differ = 0, mask_same = 0;
  for (const auto& [name, content] : a) {
    if (name.rfind("rgb/", 0) == 0) rgb_differ += content != b.at(name);
    if (name.rfind("masks/", 0) == 0) mask_same += content == b.at(name);
  }
  EXPECT_EQ(rgb_differ, 2u);
  EXPECT_EQ(mask_same, 2u);  // geometry does not depend on the seed
  EXPECT_NE(a.at("prior/drift-0.07.txt"), b.at("prior/drift-0.07.txt"));
}

TEST(GeneratorDeterminism, YamlRoundTripGeneratesTheSameBytes) {
  Scene s = makePreset("push-clear");
  resizeScene(s, 80, 60);
  const std::string dir = tessera::testing::makeTempDir("synth-yaml-rt");
  saveSceneYaml(dir + "/scene.yaml", s);
  const Scene loaded = loadSceneYaml(dir + "/scene.yaml");
  expectSameBytes(generate(s, 2, 3), generate(loaded, 2, 3));
}

TEST(GeneratorDeterminism, StaleFramesOfAnEarlierRunAreRemoved) {
  const Scene s = testing::smallScene();
  const std::string dir = tessera::testing::makeTempDir("synth-stale");
  GeneratorOptions opt;
  opt.out_dir = dir;
  opt.frames = 4;
  generateSequence(s, opt);
  opt.frames = 2;
  const GenerationResult r = generateSequence(s, opt);
  EXPECT_EQ(r.frames, 2);
  std::size_t pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/rgb"))
    pngs += e.is_regular_file();
  EXPECT_EQ(pngs, 2u);
}

}  // namespace
}  // namespace tessera::synth
