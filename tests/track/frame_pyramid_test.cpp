#include "slam/track/frame_pyramid.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "slam/core/error.h"
#include "slam/track/dense_residuals.h"

namespace tessera::track {
namespace {

core::Intrinsics vga() { return core::Intrinsics::preset("tum-ros-default"); }

TEST(FramePyramid, VgaGivesQvgaToCoarsestWithScaledIntrinsics) {
  const cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar(10, 20, 30));
  const cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(2.0f));
  const FramePyramid p = FramePyramid::build(bgr, depth, vga(), TrackOptions());
  ASSERT_EQ(p.levels(), 5);
  EXPECT_EQ(p.inputSize(), cv::Size(640, 480));
  const int widths[] = {320, 160, 80, 40, 20};
  for (int l = 0; l < 5; ++l) {
    const PyramidLevel& L = p.level(l);
    EXPECT_EQ(L.grey.cols, widths[l]);
    EXPECT_EQ(L.depth.rows, widths[l] * 3 / 4);
    EXPECT_EQ(L.K.width, widths[l]);
    const double f = widths[l] / 640.0;
    EXPECT_NEAR(L.K.fx, 525.0 * f, 1e-12);
    EXPECT_NEAR(L.K.cx, (319.5 + 0.5) * f - 0.5, 1e-12);
    EXPECT_EQ(L.valid, static_cast<int>(L.depth.total()));
    EXPECT_NEAR(L.depth.at<float>(3, 4), 2.0f, 1e-6);
    // ITU-R 601 luma of (B, G, R) = (10, 20, 30)
    EXPECT_NEAR(L.grey.at<float>(2, 2), (0.299 * 30 + 0.587 * 20 + 0.114 * 10) / 255.0, 2e-3);
  }
}

TEST(FramePyramid, InvalidDepthIsZeroAndNeverAveragedIn) {
  cv::Mat depth(480, 640, CV_32FC1, cv::Scalar(1.5f));
  depth.at<float>(0, 0) = std::numeric_limits<float>::quiet_NaN();
  depth.at<float>(0, 1) = std::numeric_limits<float>::infinity();
  depth.at<float>(1, 0) = -1.0f;
  depth.at<float>(1, 1) = 0.0f;  // the whole first 2x2 block invalid
  depth.at<float>(0, 2) = 3.0f;  // an occluded sample: not averaged with 1.5
  const cv::Mat bgr(480, 640, CV_8UC3, cv::Scalar::all(100));
  const FramePyramid p = FramePyramid::build(bgr, depth, vga(), TrackOptions());
  EXPECT_EQ(p.level(0).depth.at<float>(0, 0), 0.0f);
  EXPECT_FLOAT_EQ(p.level(0).depth.at<float>(0, 1), 1.5f);
  EXPECT_EQ(p.level(0).valid, 320 * 240 - 1);
  for (int l = 0; l < p.levels(); ++l) {
    EXPECT_TRUE(cv::checkRange(p.level(l).depth)) << l;
    EXPECT_TRUE(cv::checkRange(p.level(l).depth_dx)) << l;
  }
}

TEST(FramePyramid, GradientsOfARamp) {
  cv::Mat depth(480, 640, CV_32FC1), bgr(480, 640, CV_8UC1);
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      depth.at<float>(v, u) = 1.0f + 0.002f * u;
      bgr.at<uint8_t>(v, u) = static_cast<uint8_t>(v / 2);
    }
  }
  const FramePyramid p = FramePyramid::build(bgr, depth, vga(), TrackOptions());
  const PyramidLevel& L = p.level(0);
  EXPECT_NEAR(L.depth_dx.at<float>(100, 100), 0.004f, 1e-5);
  EXPECT_NEAR(L.depth_dy.at<float>(100, 100), 0.0f, 1e-6);
  EXPECT_NEAR(L.grey_dy.at<float>(100, 100), 1.0 / 255.0, 1e-4);
  EXPECT_NEAR(L.grey_dx.at<float>(100, 100), 0.0f, 1e-6);
}

TEST(FramePyramid, TheAlignmentLevelsAreDenoisedAndTheJudgedLevelsAreNot) {
  // A quantised ramp: with depth_smooth_radius the alignment's levels differ from level(l),
  // level(l) is the radius-0 pyramid bit for bit, and both have the same valid pixels.
  cv::Mat depth(480, 640, CV_32FC1), bgr(480, 640, CV_8UC1, cv::Scalar(90));
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      depth.at<float>(v, u) = std::round((1.5f + 0.002f * u) / 0.02f) * 0.02f;  // 2 cm steps
    }
  }
  depth.at<float>(200, 300) = 0.0f;
  TrackOptions off;
  off.depth_smooth_radius = 0;
  const FramePyramid raw = FramePyramid::build(bgr, depth, vga(), off);
  const FramePyramid p = FramePyramid::build(bgr, depth, vga(), TrackOptions());
  for (int l = 0; l < p.levels(); ++l) {
    EXPECT_EQ(cv::norm(p.level(l).depth, raw.level(l).depth, cv::NORM_INF), 0.0) << l;
    EXPECT_EQ(&raw.alignmentLevel(l), &raw.level(l));
    const PyramidLevel& A = p.alignmentLevel(l);
    EXPECT_EQ(A.valid, p.level(l).valid) << l;
    EXPECT_EQ(cv::countNonZero((A.depth > 0) != (p.level(l).depth > 0)), 0) << l;
    EXPECT_EQ(A.grey.data, p.level(l).grey.data);  // shared, not copied
  }
  const PyramidLevel& A0 = p.alignmentLevel(0);
  EXPECT_GT(cv::norm(A0.depth, raw.level(0).depth, cv::NORM_INF), 0.001);
  // The staircase's slope is everywhere in the denoised gradient (4 mm per QVGA pixel), not
  // only at the steps.
  int near_slope = 0, n = 0;
  for (int u = 20; u < 300; ++u, ++n) {
    near_slope += std::abs(A0.depth_dx.at<float>(60, u) - 0.004f) < 0.0015f;
  }
  EXPECT_GT(near_slope, 0.9 * n);
  int raw_near = 0;
  for (int u = 20; u < 300; ++u)
    raw_near += std::abs(raw.level(0).depth_dx.at<float>(60, u) - 0.004f) < 0.0015f;
  EXPECT_LT(raw_near, 0.6 * n);
}

TEST(FramePyramid, BadInputThrows) {
  const core::Intrinsics K = vga();
  const cv::Mat bgr(480, 640, CV_8UC3), depth(480, 640, CV_32FC1, cv::Scalar(1.0f));
  const TrackOptions o;
  EXPECT_THROW(FramePyramid::build(cv::Mat(), depth, K, o), core::ParameterError);
  EXPECT_THROW(FramePyramid::build(bgr, cv::Mat(480, 640, CV_16UC1), K, o), core::ParameterError);
  EXPECT_THROW(FramePyramid::build(bgr, cv::Mat(240, 320, CV_32FC1), K, o), core::ParameterError);
  EXPECT_THROW(FramePyramid::build(bgr, depth, K.scaled(0.5), o), core::ParameterError);
  TrackOptions deep;
  deep.pyramid_levels = 7;  // 320 -> 5 px
  EXPECT_THROW(FramePyramid::build(bgr, depth, K, deep), core::ParameterError);
}

TEST(FramePyramid, SmallerInputIsNotHalvedFirst) {
  const cv::Mat bgr(240, 320, CV_8UC3, cv::Scalar::all(50));
  const cv::Mat depth(240, 320, CV_32FC1, cv::Scalar(1.0f));
  const FramePyramid p = FramePyramid::build(bgr, depth, vga().scaled(0.5), TrackOptions());
  EXPECT_EQ(p.level(0).grey.cols, 320);
  EXPECT_EQ(p.level(0).K, vga().scaled(0.5));
}

TEST(FramePyramid, FinestReductionKeepsAtLeastTheFinestWidth) {
  EXPECT_EQ(finestReduction(640, 480, 320), 2);
  EXPECT_EQ(finestReduction(320, 240, 320), 1);
  EXPECT_EQ(finestReduction(160, 120, 320), 1);   // narrower: never enlarged
  EXPECT_EQ(finestReduction(960, 720, 320), 3);   // halvings gave 240 px
  EXPECT_EQ(finestReduction(848, 480, 320), 2);   // 424 px (halvings: 212)
  EXPECT_EQ(finestReduction(1280, 720, 320), 4);  // 320x180
  EXPECT_EQ(finestReduction(1920, 1080, 320), 6);
  EXPECT_EQ(finestReduction(4000, 20, 320), 3);  // 1333x6: never below 8x6
  EXPECT_EQ(finestReduction(639, 479, 320), 1);
  const TrackOptions o;
  EXPECT_EQ(finestNoiseScale(1, o), 1.0);  // never scaled up
  EXPECT_EQ(finestNoiseScale(2, o), 1.0);  // the reference reduction
  EXPECT_DOUBLE_EQ(finestNoiseScale(4, o), 0.25);
}

// A 960x720 input: one 3x3 reduction to 320x240, block means of grey, depth merged within a
// block but never across an occlusion edge, intrinsics in the pixel-centre convention, and the
// pre-weight noise scaled by (2/3)^2 (a QVGA or VGA input keeps 1).
TEST(FramePyramid, BlockReductionOfA960x720Input) {
  cv::Mat grey(720, 960, CV_8UC1), depth(720, 960, CV_32FC1);
  for (int v = 0; v < 720; ++v) {
    for (int u = 0; u < 960; ++u) {
      grey.at<uchar>(v, u) = static_cast<uchar>((u % 3) * 30 + (v % 3) * 3);
      // A foreground edge inside the block of columns 300-302: column 302 is 1 m behind.
      depth.at<float>(v, u) = u < 302 ? 1.0f + 0.001f * (v % 3) : 2.0f;
    }
  }
  const core::Intrinsics K = vga().scaled(1.5);
  ASSERT_EQ(K.width, 960);
  const FramePyramid p = FramePyramid::build(grey, depth, K, TrackOptions());
  const PyramidLevel& L = p.level(0);
  ASSERT_EQ(L.grey.cols, 320);
  ASSERT_EQ(L.grey.rows, 240);
  EXPECT_EQ(p.inputScale(0), 3);
  EXPECT_EQ(p.inputScale(2), 12);
  EXPECT_EQ(p.level(4).grey.cols, 20);
  // Block mean of (u % 3) * 30 + (v % 3) * 3 over 3x3: 30 + 3 = 33 grey levels.
  EXPECT_NEAR(L.grey.at<float>(10, 10), 33.0 / 255.0, 1e-6);
  EXPECT_NEAR(L.depth.at<float>(5, 5), 1.001f, 1e-6);
  // The block of columns 300-302 holds six samples at ~1 m and three at 2 m: only the near ones.
  EXPECT_NEAR(L.depth.at<float>(5, 100), 1.001f, 1e-6);
  EXPECT_NEAR(L.depth.at<float>(5, 101), 2.0f, 1e-6);
  EXPECT_NEAR(L.K.fx, K.fx / 3.0, 1e-12);
  EXPECT_NEAR(L.K.cx, (K.cx + 0.5) / 3.0 - 0.5, 1e-12);
  EXPECT_NEAR(L.noise_scale, 4.0f / 9.0f, 1e-7);  // (2 / 3)^noise_scale_exponent
  EXPECT_NEAR(p.level(3).noise_scale, 4.0f / 9.0f, 1e-7);
  TrackOptions independent;
  independent.noise_scale_exponent = 1.0;  // independent per-pixel noise: 2 / k
  EXPECT_NEAR(FramePyramid::build(grey, depth, K, independent).level(0).noise_scale, 2.0f / 3.0f,
              1e-7);
  const cv::Mat g(480, 640, CV_8UC1, cv::Scalar(9)), z(480, 640, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_EQ(FramePyramid::build(g, z, vga(), TrackOptions()).level(0).noise_scale, 1.0f);
  const cv::Mat gq(240, 320, CV_8UC1, cv::Scalar(9)), zq(240, 320, CV_32FC1, cv::Scalar(1.0f));
  EXPECT_EQ(FramePyramid::build(gq, zq, vga().scaled(0.5), TrackOptions()).level(0).noise_scale,
            1.0f);
}

// Labels sampled at each level's pixel centres: level l of a 3x3-reduced input covers blocks of
// 3 2^l input pixels, so its pixel u shows input column (2u + 1) 3 2^l / 2 (not the fraction
// input width / level width, which drifts when the width is not a multiple of the block).
TEST(FramePyramid, LabelsAreSampledAtTheLevelPixelCentres) {
  const cv::Mat g(730, 970, CV_8UC1, cv::Scalar(9)), z(730, 970, CV_32FC1, cv::Scalar(1.0f));
  core::Intrinsics K = vga().scaled(970.0 / 640.0);
  K.height = 730;
  const FramePyramid p = FramePyramid::build(g, z, K, TrackOptions());
  cv::Mat labels(730, 970, CV_32SC1);
  for (int v = 0; v < 730; ++v) {
    for (int u = 0; u < 970; ++u) labels.at<int>(v, u) = 1000 * v + u;
  }
  for (int l : {0, 2, 4}) {
    const cv::Mat r = resampleLabels(labels, p, l);
    const int s = 3 << l;
    ASSERT_EQ(r.size(), p.level(l).depth.size());
    for (int v : {0, r.rows - 1}) {
      for (int u : {0, 7, r.cols - 1}) {
        EXPECT_EQ(r.at<int>(v, u), 1000 * ((2 * v + 1) * s / 2) + (2 * u + 1) * s / 2)
            << "level " << l << " (" << u << ", " << v << ")";
      }
    }
  }
  TrackOptions full;
  full.finest_width = 970;  // k = 1: the input's own size, the label image itself
  EXPECT_EQ(resampleLabels(labels, FramePyramid::build(g, z, K, full), 0).data, labels.data);
}

}  // namespace
}  // namespace tessera::track
