// SystemOptions: YAML with nested stage sections, errors naming file and key, variant
// adjustments, JSON of every parameter.
#include "slam/system/system_options.h"

#include <gtest/gtest.h>

#include <fstream>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::system {
namespace {

std::string writeYaml(const std::string& text) {
  const std::string path = tessera::testing::makeTempDir("system-options") + "/config.yaml";
  std::ofstream(path) << text;
  return path;
}

std::string errorOf(const std::string& text) {
  const std::string path = writeYaml(text);
  try {
    SystemOptions::fromYaml(path);
  } catch (const core::InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path, 0), 0u) << e.what();  // names the file
    return e.what();
  }
  ADD_FAILURE() << "no error for:\n" << text;
  return "";
}

TEST(SystemOptions, NestedSectionsOverrideTheirStages) {
  const SystemOptions o = SystemOptions::fromYaml(
      writeYaml("variant: sf-like\n"
                "min_valid_depth_fraction: 0.1\n"
                "skip_repeated_frames: false\n"
                "segment: {min_plane_pixels: 2000, superpixel_size: 20}\n"
                "features: {max_features: 500, noise_sigma_px: 2.0}\n"
                "matching: {ratio: 0.7}\n"
                "association: {max_plane_distance: 0.05}\n"
                "multimotion: {lambda_2: 25, plane: {lambda_h: 1000}, prior: {min_inliers: 8}}\n"
                "track: {static_threshold: 0.6, pyramid_levels: 4}\n"
                "opencv: {max_depth: 5.0}\n"
                "map: {enabled: true, stable_confidence: 2.5, refine_frame_weight: 0.5, "
                "keyframe_max_frames: 7}\n"));
  EXPECT_EQ(o.variant, Variant::kSfLike);
  EXPECT_DOUBLE_EQ(o.min_valid_depth_fraction, 0.1);
  EXPECT_FALSE(o.skip_repeated_frames);
  EXPECT_TRUE(SystemOptions().skip_repeated_frames);
  EXPECT_EQ(o.segment.min_plane_pixels, 2000);
  EXPECT_EQ(o.segment.superpixel_size, 20);
  EXPECT_EQ(o.features.max_features, 500);
  EXPECT_DOUBLE_EQ(o.features.noise.sigma_px, 2.0);
  EXPECT_DOUBLE_EQ(o.matching.ratio, 0.7);
  EXPECT_DOUBLE_EQ(o.association.max_plane_distance, 0.05);
  EXPECT_DOUBLE_EQ(o.multimotion.lambda_2, 25);
  EXPECT_DOUBLE_EQ(o.multimotion.plane.lambda_h, 1000);
  EXPECT_EQ(o.multimotion.prior.min_inliers, 8);
  EXPECT_DOUBLE_EQ(o.track.static_threshold, 0.6);
  EXPECT_EQ(o.track.pyramid_levels, 4);
  EXPECT_DOUBLE_EQ(o.opencv.max_depth, 5.0);
  EXPECT_TRUE(o.map.enabled);
  EXPECT_DOUBLE_EQ(o.map.stable_confidence, 2.5);
  EXPECT_DOUBLE_EQ(o.map.refine_frame_weight, 0.5);
  EXPECT_EQ(o.map.keyframe_max_frames, 7);
  // -1 (the default): a keyframe for `ours` and ours-prior, the denoised level for
  // ours-prior only; an explicit value for every variant.
  SystemOptions d;
  EXPECT_EQ(d.map.keyframe_max_frames, -1);
  EXPECT_EQ(d.map.keyframe_denoised, -1);
  for (Variant v : {Variant::kOurs, Variant::kOursPrior}) {
    d.variant = v;
    EXPECT_EQ(d.variantAdjusted().map.keyframe_max_frames, kOursKeyframeFrames) << variantName(v);
    EXPECT_EQ(d.variantAdjusted().map.keyframe_denoised, v == Variant::kOursPrior ? 1 : 0);
  }
  for (Variant v : {Variant::kDenseStatic, Variant::kSfLike}) {
    d.variant = v;
    EXPECT_EQ(d.variantAdjusted().map.keyframe_max_frames, 0) << variantName(v);
    EXPECT_EQ(d.variantAdjusted().map.keyframe_denoised, 0) << variantName(v);
  }
  d.variant = Variant::kOurs;
  d.map.keyframe_max_frames = 0;
  d.map.keyframe_denoised = 1;
  EXPECT_EQ(d.variantAdjusted().map.keyframe_max_frames, 0);
  EXPECT_EQ(d.variantAdjusted().map.keyframe_denoised, 1);
  d.map.keyframe_denoised = 2;
  EXPECT_THROW(d.map.validate(), core::ParameterError);
  EXPECT_NE(errorOf("map: {keyframe_denoised: yes}\n").find("keyframe_denoised"),
            std::string::npos);
  SystemOptions explicit_n = o;
  explicit_n.variant = Variant::kOursPrior;
  EXPECT_EQ(explicit_n.variantAdjusted().map.keyframe_max_frames, 7);
}

TEST(SystemOptions, ErrorsNameTheKey) {
  EXPECT_NE(errorOf("colour: 1\n").find("unknown key 'colour'"), std::string::npos);
  EXPECT_NE(errorOf("features: {max_feature: 3}\n").find("features.max_feature"),
            std::string::npos);
  EXPECT_NE(errorOf("multimotion: {plane: {lambda: 3}}\n").find("multimotion.plane.lambda"),
            std::string::npos);
  EXPECT_NE(errorOf("variant: best\n").find("unknown variant 'best'"), std::string::npos);
  EXPECT_NE(errorOf("segment: {block_sise: 3}\n").find("in 'segment'"), std::string::npos);
  EXPECT_NE(errorOf("segment: {block_sise: 3}\n").find("block_sise"), std::string::npos);
  EXPECT_NE(errorOf("track: {static_threshold: 2}\n").find("in 'track'"), std::string::npos);
  EXPECT_NE(errorOf("matching: {ratio: abc}\n").find("matching.ratio"), std::string::npos);
  EXPECT_NE(errorOf("map: {enable: true}\n").find("map.enable"), std::string::npos);
  EXPECT_NE(errorOf("map: {refine_iterations: -1}\n").find("MapOptions.refine_iterations"),
            std::string::npos);
  EXPECT_NE(errorOf("map: {refine_frame_weight: -1}\n").find("refine_frame_weight"),
            std::string::npos);
  EXPECT_NE(errorOf("min_valid_depth_fraction: 1.5\n").find("min_valid_depth_fraction"),
            std::string::npos);
}

TEST(SystemOptions, VariantAdjustments) {
  SystemOptions o;
  o.variant = Variant::kDenseStatic;
  EXPECT_FALSE(o.variantAdjusted().track.estimate_gamma);
  EXPECT_TRUE(o.track.estimate_gamma);
  o.variant = Variant::kSfLike;
  EXPECT_GT(o.variantAdjusted().segment.minPlanePixelsFor(640, 480), 640 * 480);
  o.variant = Variant::kOursPrior;
  EXPECT_EQ(o.variantAdjusted().segment.min_plane_pixels, o.segment.min_plane_pixels);
}

TEST(SystemOptions, JsonHasEveryStageAndTheVariant) {
  SystemOptions o;
  o.variant = Variant::kDenseStatic;
  const nlohmann::ordered_json j = o.toJson();
  EXPECT_EQ(j["variant"], "dense-static");
  for (const char* k : {"segment", "features", "matching", "association", "multimotion", "track",
                        "opencv", "map"}) {
    EXPECT_TRUE(j.contains(k)) << k;
  }
  EXPECT_EQ(j["track"]["estimate_gamma"], false);  // as run
  EXPECT_EQ(j["skip_repeated_frames"], true);
  EXPECT_EQ(j["segment"]["min_plane_pixels"], 3000);
  EXPECT_EQ(j["multimotion"]["plane"]["lambda_h"], 1e4);
}

}  // namespace
}  // namespace tessera::system
