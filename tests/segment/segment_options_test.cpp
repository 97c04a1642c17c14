// The options struct: validation, scaling with image size, YAML overrides.
#include "slam/segment/segment_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <utility>
#include <vector>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::segment {
namespace {

TEST(SegmentOptions, DefaultsAreValidAndPeacConverted) {
  const SegmentOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_DOUBLE_EQ(o.mse_sigma, 1.6e-3);  // 1.6e-6 /mm in metres
  EXPECT_DOUBLE_EQ(o.mse_eps_init, 0.005);
  EXPECT_DOUBLE_EQ(o.mse_eps_merge, 0.008);
  EXPECT_EQ(o.blockSizeFor(640), 10);
  EXPECT_EQ(o.minPlanePixelsFor(640, 480), 3000);
}

TEST(SegmentOptions, PixelSizesScaleWithTheImage) {
  const SegmentOptions o;
  EXPECT_EQ(o.blockSizeFor(320), 5);
  EXPECT_EQ(o.minPlanePixelsFor(320, 240), 750);
  EXPECT_EQ(o.blockSizeFor(1280), 20);
  EXPECT_EQ(o.minPlanePixelsFor(1280, 960), 12000);
  EXPECT_EQ(o.superpixelSizeFor(320), 8);
  EXPECT_EQ(o.planeFragmentMaxPixelsFor(320, 240), 16);
  EXPECT_GE(o.blockSizeFor(16), 2);
}

TEST(SegmentOptions, InvalidValuesAreRejectedByName) {
  // Each case breaks one field of the defaults; the error must name it.
  const std::vector<std::pair<std::string, std::function<void(SegmentOptions&)>>> cases = {
      {"block_size", [](SegmentOptions& o) { o.block_size = 1; }},
      {"mse_eps_merge", [](SegmentOptions& o) { o.mse_eps_merge = -1; }},
      {"merge_max_angle_deg", [](SegmentOptions& o) { o.merge_max_angle_deg = 200; }},
      {"merge_angle_min_conditioning",
       [](SegmentOptions& o) { o.merge_angle_min_conditioning = -1; }},
      {"flat_sample_step", [](SegmentOptions& o) { o.flat_sample_step = 0; }},
      {"flat_min_bulge", [](SegmentOptions& o) { o.flat_min_bulge = -0.001; }},
      {"init_depth_far", [](SegmentOptions& o) { o.init_depth_far = 0.1; }},
      {"superpixel_downsample", [](SegmentOptions& o) { o.superpixel_downsample = 20; }},
      {"refine_eps", [](SegmentOptions& o) { o.refine_eps = std::nan(""); }},
      {"refine_crease_min_angle_deg",
       [](SegmentOptions& o) { o.refine_crease_min_angle_deg = 90; }},
      {"refine_crease_min_angle_deg",
       [](SegmentOptions& o) { o.refine_crease_min_angle_deg = -1; }},
  };
  for (const auto& [field, breakIt] : cases) {
    SegmentOptions o;
    breakIt(o);
    try {
      o.validate();
      ADD_FAILURE() << field << " accepted";
    } catch (const core::ParameterError& e) {
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(SegmentOptions, YamlOverridesAndUnknownKeys) {
  const std::string dir = tessera::testing::makeTempDir("segment-options");
  const std::string good = dir + "/good.yaml";
  std::ofstream(good) << "block_size: 8\nmse_eps_merge: 0.01\nparallel: false\n";
  const SegmentOptions o = SegmentOptions::fromYaml(good);
  EXPECT_EQ(o.block_size, 8);
  EXPECT_DOUBLE_EQ(o.mse_eps_merge, 0.01);
  EXPECT_FALSE(o.parallel);
  EXPECT_DOUBLE_EQ(o.mse_sigma, SegmentOptions{}.mse_sigma);

  const std::string typo = dir + "/typo.yaml";
  std::ofstream(typo) << "blok_size: 8\n";
  try {
    SegmentOptions::fromYaml(typo);
    FAIL() << "expected core::InputError";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("blok_size"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find(typo), std::string::npos);
  }
  const std::string bad = dir + "/bad.yaml";
  std::ofstream(bad) << "block_size: ten\n";
  EXPECT_THROW(SegmentOptions::fromYaml(bad), core::InputError);
  const std::string invalid = dir + "/invalid.yaml";
  std::ofstream(invalid) << "block_size: 0\n";
  EXPECT_THROW(SegmentOptions::fromYaml(invalid), core::InputError);
  EXPECT_THROW(SegmentOptions::fromYaml(dir + "/missing.yaml"), core::InputError);
}

// run.json records the options through toJson: it must hold every field fromYaml reads, and
// read back to the same values (here with non-default ones, so a getter of the wrong field or a
// missing key shows).
TEST(SegmentOptions, JsonHasEveryFieldAndReadsBack) {
  SegmentOptions o;
  o.block_size = 12;
  o.join_occluded_planes = false;
  o.join_max_behind_share = 0.2;
  o.join_refuse_ambiguous = false;
  o.merge_excess_noise_k = 2.5;
  o.flat_max_curvature = 1.5;
  o.parallel = false;
  const nlohmann::ordered_json j = o.toJson();
  for (const char* key :
       {"block_size", "join_occluded_planes", "join_max_behind_share", "join_refuse_ambiguous",
        "merge_excess_noise_k", "merge_excess_rms", "flat_max_curvature", "superpixel_size",
        "plane_graph_min_border", "parallel"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  const std::string path = tessera::testing::makeTempDir("segment-options-json") + "/o.json";
  std::ofstream(path) << j.dump(2);
  EXPECT_EQ(SegmentOptions::fromYaml(path).toJson(), j);
  EXPECT_NE(SegmentOptions{}.toJson(), j);
}

}  // namespace
}  // namespace tessera::segment
