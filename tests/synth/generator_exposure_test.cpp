// The generator applies the sensor model's exposure drift: every colour frame is the ideal
// render times that frame's gain of SensorModel::exposureWalk (one rounding), the gains walk,
// and scene.json records them.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "datasets/synth/generator.h"
#include "datasets/synth/presets.h"
#include "datasets/synth/seeds.h"
#include "datasets/synth/sensor_model.h"
#include "synth_test_scene.h"
#include "tests/testing/test_data.h"

namespace tessera::synth {
namespace {

constexpr int kFrames = 5;

GenerationResult generate(const Scene& s, const std::string& dir) {
  GeneratorOptions opt;
  opt.out_dir = dir;
  opt.frames = kFrames;
  return generateSequence(s, opt);
}

std::vector<std::string> rgbNames(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& e : std::filesystem::directory_iterator(dir + "/rgb"))
    names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

TEST(GeneratorExposure, ColourFramesFollowTheExposureWalk) {
  Scene ideal = testing::smallScene();
  resizeScene(ideal, 80, 60);
  ideal.sensor_enabled = false;
  Scene drift = ideal;
  drift.sensor_enabled = true;
  SensorOptions& o = drift.sensor;
  o.axial_noise = o.lateral_noise = o.quantisation = o.range_limits = o.grazing_dropout =
      o.shadows = o.colour_noise = false;
  o.exposure_drift = true;
  o.exposure_step = 0.03;  // large steps, so 5 frames show a clear drift
  const std::string a = tessera::testing::makeTempDir("synth-exp-ideal");
  const std::string b = tessera::testing::makeTempDir("synth-exp-drift");
  const GenerationResult ra = generate(ideal, a);
  const GenerationResult rb = generate(drift, b);

  ASSERT_EQ(ra.exposure_gain, std::vector<double>(kFrames, 1.0));
  const std::vector<double> walk =
      SensorModel(o).exposureWalk(deriveSeed(drift.seed, "exposure"), kFrames);
  ASSERT_EQ(rb.exposure_gain, walk);
  double lo = 1.0, hi = 1.0;
  for (const double g : walk) {
    lo = std::min(lo, g);
    hi = std::max(hi, g);
    EXPECT_LE(std::abs(g - 1.0), o.exposure_range + 1e-12);
  }
  EXPECT_GT(hi - lo, 0.01);

  const std::vector<std::string> names = rgbNames(a);
  ASSERT_EQ(names.size(), static_cast<std::size_t>(kFrames));
  for (int i = 0; i < kFrames; ++i) {
    const cv::Mat base = cv::imread(a + "/rgb/" + names[i], cv::IMREAD_UNCHANGED);
    const cv::Mat got = cv::imread(b + "/rgb/" + names[i], cv::IMREAD_UNCHANGED);
    ASSERT_EQ(base.size(), got.size());
    cv::Mat expected = base.clone();
    expected.forEach<cv::Vec3b>([&](cv::Vec3b& p, const int*) {
      for (int c = 0; c < 3; ++c) p[c] = cv::saturate_cast<uchar>(p[c] * walk[i]);
    });
    EXPECT_EQ(cv::norm(expected, got, cv::NORM_INF), 0.0) << "frame " << i;
    if (std::abs(walk[i] - 1.0) > 0.01) {
      EXPECT_GT(cv::norm(base, got, cv::NORM_INF), 0.0);
    }
  }
  const nlohmann::json j = nlohmann::json::parse(testing::readFile(b + "/scene.json"));
  ASSERT_EQ(j["exposure_gain"]["per_frame"].size(), static_cast<std::size_t>(kFrames));
  EXPECT_NEAR(j["exposure_gain"]["per_frame"][kFrames - 1].get<double>(), walk.back(), 1e-6);
}

TEST(GeneratorExposure, OffMeansGainOne) {
  Scene s = testing::smallScene();
  resizeScene(s, 80, 60);
  s.sensor.exposure_drift = false;
  const GenerationResult r = generate(s, tessera::testing::makeTempDir("synth-exp-off"));
  EXPECT_EQ(r.exposure_gain, std::vector<double>(kFrames, 1.0));
}

}  // namespace
}  // namespace tessera::synth
