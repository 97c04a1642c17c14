// `tessera synth` end to end through the command-line entry point.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>
#include <vector>

#include "datasets/synth/scene_yaml.h"
#include "experiments/cli.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

int run(std::vector<std::string> args) {
  args.insert(args.begin(), "tessera");
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  return experiments::runCli(static_cast<int>(argv.size()), argv.data());
}

TEST(CliSynth, ListsDumpsAndGenerates) {
  EXPECT_EQ(run({"synth", "--list"}), 0);
  const std::string dir = tessera::testing::makeTempDir("synth-cli");
  ASSERT_EQ(run({"synth", "--preset", "walking", "--dump-scene", dir + "/w.yaml", "--seed", "5"}),
            0);
  const Scene s = loadSceneYaml(dir + "/w.yaml");
  EXPECT_EQ(s.seed, 5u);
  EXPECT_EQ(s.name, "walking");
  ASSERT_EQ(run({"synth", "--scene", dir + "/w.yaml", "--out", dir + "/out", "--frames", "3",
                 "--width", "80", "--height", "60", "--check"}),
            0);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/scene.json"));
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/prior/drift-0.07.txt"));
  std::size_t pngs = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/out/masks"))
    pngs += e.is_regular_file();
  EXPECT_EQ(pngs, 3u);
}

TEST(CliSynth, RejectsBadArguments) {
  EXPECT_EQ(run({"synth", "--preset", "walking", "--scene", "x.yaml", "--out", "/tmp/x"}), 1);
  EXPECT_EQ(run({"synth", "--preset", "no-such-preset", "--out", "/tmp/x"}), 1);
  EXPECT_EQ(run({"synth", "--preset", "walking"}), 1);  // nothing to do without --out
  EXPECT_EQ(run({"synth", "--preset", "walking", "--width", "80", "--out", "/tmp/x"}), 1);
  EXPECT_EQ(run({"synth", "--scene", "/nonexistent/scene.yaml", "--out", "/tmp/x"}), 1);
}

}  // namespace
}  // namespace tessera::synth
