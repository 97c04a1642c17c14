#include "slam/track/track_options.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::track {
namespace {

std::string writeFile(const std::string& dir, const std::string& name, const std::string& text) {
  const std::string path = dir + "/" + name;
  std::ofstream(path) << text;
  return path;
}

TEST(TrackOptions, DefaultsAreValidAndDocumentedValues) {
  const TrackOptions o;
  EXPECT_NO_THROW(o.validate());
  EXPECT_EQ(o.pyramid_levels, 5);
  EXPECT_EQ(o.finest_width, 320);
  EXPECT_EQ(o.iterations_per_level, 3);
  EXPECT_EQ(o.max_irls_iterations, 6);
  EXPECT_DOUBLE_EQ(o.cauchy_c_factor, 0.5);
  EXPECT_DOUBLE_EQ(o.photometric_weight, 0.15);
  EXPECT_DOUBLE_EQ(o.lambda_reg, 0.35);
  EXPECT_DOUBLE_EQ(o.lambda_prior, 0.5);
  EXPECT_DOUBLE_EQ(o.kb, 1.05);
  EXPECT_TRUE(o.estimate_gamma);
  EXPECT_DOUBLE_EQ(o.static_threshold, 0.5);
  EXPECT_TRUE(o.estimate_exposure_gain);
  EXPECT_LT(o.grey_blur_sigma, 0.0);      // automatic: dense-static's blur only
  EXPECT_EQ(o.noise_reference_block, 2);  // the VGA -> QVGA reduction of every default
  EXPECT_DOUBLE_EQ(o.noise_scale_exponent, 2.0);
  EXPECT_DOUBLE_EQ(o.restart_static_share, 0.05);  // docs/track.md "Session 17"
  EXPECT_DOUBLE_EQ(o.restart_min_static_share, 0.2);
  EXPECT_DOUBLE_EQ(o.restart_gate, 2.0);
  EXPECT_EQ(o.restart_max_solves, 2);
}

TEST(TrackOptions, JsonDumpReadsBackAsYaml) {
  TrackOptions o;
  o.kb = 1.5;
  o.estimate_gamma = false;
  o.pyramid_levels = 4;
  o.lambda_p = 0.123456789012345;
  o.prior_translation_scale = 1.0 / 3.0;
  const std::string dir = testing::makeTempDir("track-options");
  const std::string path = writeFile(dir, "o.yaml", o.toJson().dump(2));
  const TrackOptions back = TrackOptions::fromYaml(path);
  EXPECT_TRUE(back == o);
  EXPECT_EQ(back.toJson(), o.toJson());
  EXPECT_TRUE(TrackOptions::fromJson(o.toJson()) == o);
  EXPECT_FALSE(TrackOptions() == o);
}

TEST(TrackOptions, YamlSubsetKeepsOtherDefaults) {
  const std::string dir = testing::makeTempDir("track-options");
  const TrackOptions o =
      TrackOptions::fromYaml(writeFile(dir, "o.yaml", "kb: 1.5\nestimate_gamma: false\n"));
  EXPECT_DOUBLE_EQ(o.kb, 1.5);
  EXPECT_FALSE(o.estimate_gamma);
  EXPECT_DOUBLE_EQ(o.lambda_reg, TrackOptions().lambda_reg);
  EXPECT_TRUE(TrackOptions::fromYaml(writeFile(dir, "empty.yaml", "")) == TrackOptions());
}

TEST(TrackOptions, UnknownKeyNamesFileAndKey) {
  const std::string dir = testing::makeTempDir("track-options");
  const std::string path = writeFile(dir, "bad.yaml", "kb: 1.1\nlambda_typo: 2\n");
  try {
    TrackOptions::fromYaml(path);
    FAIL() << "no error";
  } catch (const core::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("lambda_typo"), std::string::npos) << e.what();
  }
}

TEST(TrackOptions, BadValuesAreInputErrors) {
  const std::string dir = testing::makeTempDir("track-options");
  EXPECT_THROW(TrackOptions::fromYaml(writeFile(dir, "a.yaml", "kb: fast\n")), core::InputError);
  EXPECT_THROW(TrackOptions::fromYaml(writeFile(dir, "b.yaml", "static_threshold: 1.5\n")),
               core::InputError);
  EXPECT_THROW(TrackOptions::fromYaml(writeFile(dir, "c.yaml", "- 1\n- 2\n")), core::InputError);
  EXPECT_THROW(TrackOptions::fromYaml(dir + "/missing.yaml"), core::InputError);
  EXPECT_THROW(TrackOptions::fromJson(nlohmann::json{{"nope", 1}}), core::InputError);
}

TEST(TrackOptions, ValidateNamesTheField) {
  TrackOptions o;
  o.gamma_softness = 0;
  try {
    o.validate();
    FAIL() << "no error";
  } catch (const core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("gamma_softness"), std::string::npos);
  }
  o = TrackOptions();
  o.pyramid_levels = 0;
  EXPECT_THROW(o.validate(), core::ParameterError);
  o = TrackOptions();
  o.max_depth = o.min_depth;
  EXPECT_THROW(o.validate(), core::ParameterError);
  for (auto bad : {+[](TrackOptions& t) { t.grey_blur_sigma = std::nan(""); },
                   +[](TrackOptions& t) { t.exposure_gain_max_gradient = 0.0; },
                   +[](TrackOptions& t) { t.exposure_gain_level = -1; },
                   +[](TrackOptions& t) { t.noise_reference_block = 0; },
                   +[](TrackOptions& t) { t.noise_scale_exponent = -1.0; },
                   +[](TrackOptions& t) { t.restart_static_share = 1.5; },
                   +[](TrackOptions& t) { t.restart_min_static_share = -0.1; },
                   +[](TrackOptions& t) { t.restart_gate = 0.0; },
                   +[](TrackOptions& t) { t.restart_max_solves = -1; },
                   +[](TrackOptions& t) { t.ratio_margin_quantile = 1.5; },
                   +[](TrackOptions& t) { t.ratio_margin_quantile = std::nan(""); }}) {
    o = TrackOptions();
    bad(o);
    try {
      o.validate();
      FAIL() << "no error";
    } catch (const core::ParameterError& e) {
      const std::string w = e.what();
      EXPECT_TRUE(w.find("grey_blur_sigma") != std::string::npos ||
                  w.find("exposure_gain") != std::string::npos ||
                  w.find("noise_reference_block") != std::string::npos ||
                  w.find("noise_scale_exponent") != std::string::npos ||
                  w.find("restart_") != std::string::npos ||
                  w.find("ratio_margin_quantile") != std::string::npos)
          << w;
    }
  }
}

}  // namespace
}  // namespace tessera::track
