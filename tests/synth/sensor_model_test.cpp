#include "datasets/synth/sensor_model.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::synth {
namespace {

SensorOptions only(bool SensorOptions::*flag) {
  SensorOptions o;
  o.axial_noise = o.lateral_noise = o.quantisation = o.range_limits = o.grazing_dropout =
      o.shadows = o.colour_noise = o.exposure_drift = false;
  o.*flag = true;
  return o;
}

const core::Intrinsics kK = core::Intrinsics::preset("tum-ros-default");

TEST(SensorModel, AxialNoiseMatchesModel) {
  const SensorModel m(only(&SensorOptions::axial_noise));
  std::mt19937_64 rng(1);
  for (double z : {1.0, 2.0, 3.5}) {
    cv::Mat depth(480, 640, CV_32F, cv::Scalar(z));
    m.applyDepth(depth, cv::Mat(), kK, rng);
    cv::Scalar mean, stddev;
    cv::meanStdDev(depth, mean, stddev);
    EXPECT_NEAR(mean[0], z, 1e-4) << z;
    // float storage adds ~1e-7 m of rounding; 307200 samples: ~0.2 % sampling error.
    EXPECT_NEAR(stddev[0], m.axialSigma(z), 0.01 * m.axialSigma(z)) << z;
  }
  EXPECT_NEAR(m.axialSigma(2.0), 0.0012 + 0.0019 * 1.6 * 1.6, 1e-15);
}

TEST(SensorModel, QuantisationStepsInDisparity) {
  const SensorModel m(only(&SensorOptions::quantisation));
  const double f = 525.0, fb = f * 0.075;
  for (double z : {0.8, 1.7, 3.1}) {
    const double q = m.quantise(z, f);
    const double disparity_steps = fb / q * 8.0;
    EXPECT_NEAR(disparity_steps, std::round(disparity_steps), 1e-9);
    EXPECT_LT(std::abs(q - z), z * z / (8.0 * fb));  // within one step
  }
}

TEST(SensorModel, RangeLimits) {
  const SensorModel m(only(&SensorOptions::range_limits));
  std::mt19937_64 rng(1);
  cv::Mat depth(2, 3, CV_32F);
  depth.at<float>(0, 0) = 0.3f;
  depth.at<float>(0, 1) = 1.0f;
  depth.at<float>(0, 2) = 5.0f;
  depth.row(1) = 0.f;
  m.applyDepth(depth, cv::Mat(), kK, rng);
  EXPECT_EQ(depth.at<float>(0, 0), 0.f);
  EXPECT_EQ(depth.at<float>(0, 1), 1.0f);
  EXPECT_EQ(depth.at<float>(0, 2), 0.f);
  EXPECT_EQ(cv::countNonZero(depth.row(1)), 0);
}

TEST(SensorModel, ProjectorShadowWidthFollowsGeometry) {
  SensorOptions o = only(&SensorOptions::shadows);
  const SensorModel m(o);
  std::mt19937_64 rng(1);
  // Foreground 1 m in the right half, background 3 m: the projector (+x) casts a shadow on the
  // background left of the foreground's left edge, f b (1/1 - 1/3) = 26.25 px wide.
  cv::Mat depth(10, 640, CV_32F, cv::Scalar(3.0));
  depth.colRange(320, 640) = 1.0;
  m.applyDepth(depth, cv::Mat(), kK, rng);
  int shadow = 0;
  for (int u = 0; u < 320; ++u) shadow += depth.at<float>(5, u) == 0.f;
  const double expected = 525.0 * 0.075 * (1.0 - 1.0 / 3.0);
  EXPECT_NEAR(shadow, expected, 2.0);
  // Everything in the shadow is contiguous and ends at the edge.
  for (int u = 319; u > 320 - expected + 2; --u) EXPECT_EQ(depth.at<float>(5, u), 0.f) << u;
  EXPECT_GT(depth.at<float>(5, 100), 0.f);
  // The foreground keeps its depth except the mixed-pixel band at the edge.
  EXPECT_EQ(depth.at<float>(5, 400), 1.0f);
  // Mirror case: foreground on the left leaves the background lit (only the 1-px edge band).
  cv::Mat mirror(10, 640, CV_32F, cv::Scalar(3.0));
  mirror.colRange(0, 320) = 1.0;
  m.applyDepth(mirror, cv::Mat(), kK, rng);
  int lost = 0;
  for (int u = 320; u < 640; ++u) lost += mirror.at<float>(5, u) == 0.f;
  EXPECT_LE(lost, 1);
}

TEST(SensorModel, GrazingDropout) {
  const SensorModel m(only(&SensorOptions::grazing_dropout));
  std::mt19937_64 rng(1);
  cv::Mat depth(100, 100, CV_32F, cv::Scalar(2.0));
  cv::Mat frontal(100, 100, CV_32FC3, cv::Scalar(0, 0, -1));
  cv::Mat grazing(100, 100, CV_32FC3, cv::Scalar(0, 1, 0));  // plane containing the rays ~
  cv::Mat d1 = depth.clone(), d2 = depth.clone();
  // Use the centre region of a wide image so rays are near the optical axis.
  core::Intrinsics K = kK;
  K.width = K.height = 100;
  K.cx = K.cy = 49.5;
  m.applyDepth(d1, frontal, K, rng);
  m.applyDepth(d2, grazing, K, rng);
  EXPECT_EQ(cv::countNonZero(d1), 100 * 100);
  EXPECT_LT(cv::countNonZero(d2), 100 * 100 / 10);
}

TEST(SensorModel, LateralNoiseKeepsFlatInteriorAndRaggedEdges) {
  const SensorModel m(only(&SensorOptions::lateral_noise));
  std::mt19937_64 rng(3);
  // VGA width: the jitter is specified in VGA pixels and scales with the image width.
  cv::Mat depth(100, 640, CV_32F, cv::Scalar(2.0));
  depth.colRange(100, 640) = 1.0;
  m.applyDepth(depth, cv::Mat(), kK, rng);
  EXPECT_EQ(depth.at<float>(50, 20), 2.0f);
  EXPECT_EQ(depth.at<float>(50, 180), 1.0f);
  int changed = 0;
  for (int v = 0; v < 100; ++v) changed += depth.at<float>(v, 99) != 2.0f || depth.at<float>(v, 100) != 1.0f;
  EXPECT_GT(changed, 10);
}

TEST(SensorModel, DeterministicGivenSeed) {
  const SensorModel m;
  cv::Mat a(120, 160, CV_32F, cv::Scalar(2.0)), b = a.clone();
  a.colRange(80, 160) = 1.2;
  b.colRange(80, 160) = 1.2;
  std::mt19937_64 r1(9), r2(9);
  m.applyDepth(a, cv::Mat(), kK, r1);
  m.applyDepth(b, cv::Mat(), kK, r2);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
}

TEST(SensorModel, ColourNoiseAndExposureDrift) {
  SensorOptions o = only(&SensorOptions::colour_noise);
  SensorModel m(o);
  std::mt19937_64 rng(5);
  cv::Mat img(200, 200, CV_8UC3, cv::Scalar(100, 100, 100));
  m.applyColour(img, rng);
  cv::Scalar mean, stddev;
  cv::meanStdDev(img, mean, stddev);
  EXPECT_NEAR(mean[0], 100.0, 0.1);
  EXPECT_NEAR(stddev[0], 2.0, 0.15);  // rounding to integers adds ~1/12 variance

  SensorModel drift(only(&SensorOptions::exposure_drift));
  double lo = 1.0, hi = 1.0;
  for (int i = 0; i < 2000; ++i) {
    cv::Mat px(1, 1, CV_8UC3, cv::Scalar(100, 100, 100));
    drift.applyColour(px, rng);
    lo = std::min(lo, drift.exposureGain());
    hi = std::max(hi, drift.exposureGain());
  }
  EXPECT_GE(lo, 1.0 - o.exposure_range);
  EXPECT_LE(hi, 1.0 + o.exposure_range);
  EXPECT_GT(hi - lo, 0.02);  // it does drift
}

}  // namespace
}  // namespace tessera::synth
