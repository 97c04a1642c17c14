#include "datasets/synth/textures.h"

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

namespace tessera::synth {
namespace {

cv::Mat grey(const cv::Mat& bgr) {
  cv::Mat g;
  cv::cvtColor(bgr, g, cv::COLOR_BGR2GRAY);
  return g;
}

/// Mean gradient magnitude (Sobel, levels per texel).
double meanGradient(const cv::Mat& g) {
  cv::Mat gx, gy, mag;
  cv::Sobel(g, gx, CV_32F, 1, 0);
  cv::Sobel(g, gy, CV_32F, 0, 1);
  cv::magnitude(gx, gy, mag);
  return cv::mean(mag)[0];
}

int corners(const cv::Mat& g) {
  std::vector<cv::Point2f> c;
  cv::goodFeaturesToTrack(g, c, 5000, 0.01, 4);
  return static_cast<int>(c.size());
}

bool equal(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() && cv::norm(a, b, cv::NORM_INF) == 0;
}

TEST(Textures, EveryKindIsDeterministicSeededAndRich) {
  for (const std::string& kind : textureKinds()) {
    SCOPED_TRACE(kind);
    const TextureSpec spec(kind);
    const cv::Mat a = makeSurfaceTexture(spec, 11, 2.0, 1.5, 0.5);
    ASSERT_EQ(a.type(), CV_8UC3);
    EXPECT_TRUE(equal(a, makeSurfaceTexture(spec, 11, 2.0, 1.5, 0.5)));
    if (kind == "plain") {
      cv::Scalar mean, sd;
      cv::meanStdDev(grey(a), mean, sd);
      EXPECT_EQ(sd[0], 0.0);
      continue;
    }
    EXPECT_FALSE(equal(a, makeSurfaceTexture(spec, 12, 2.0, 1.5, 0.5)));
    const cv::Mat g = grey(a);
    const double area_m2 = 3.0;
    // Corners for ORB and gradients for photometric alignment everywhere, not in one spot.
    EXPECT_GT(corners(g) / area_m2, 20.0);
    EXPECT_GT(meanGradient(g), 2.0);
    for (int r = 0; r < 2; ++r) {
      for (int c = 0; c < 2; ++c) {
        const cv::Mat q = g(cv::Rect(c * g.cols / 2, r * g.rows / 2, g.cols / 2, g.rows / 2));
        EXPECT_GT(meanGradient(q), 1.0) << "quadrant " << r << c;
      }
    }
  }
}

TEST(Textures, SizeFollowsDensityAndScale) {
  const cv::Mat a = makeSurfaceTexture(TextureSpec("concrete"), 1, 2.0, 1.0, 1.0);
  EXPECT_EQ(a.cols, static_cast<int>(2.0 * defaultDensity("concrete")));
  EXPECT_EQ(a.rows, static_cast<int>(1.0 * defaultDensity("concrete")));
  const cv::Mat b = makeSurfaceTexture(TextureSpec("concrete", 0, "", "", 100.0), 1, 2.0, 1.0, 0.5);
  EXPECT_EQ(b.cols, 100);
  const cv::Mat huge = makeSurfaceTexture(TextureSpec("concrete"), 1, 60.0, 1.0, 1.0);
  EXPECT_LE(huge.cols, 4096);
}

TEST(Textures, ExplicitColourSetsTheBase) {
  const cv::Mat red = makeSurfaceTexture(TextureSpec("plain", 0, "#ff0000"), 1, 1.0, 1.0, 1.0);
  EXPECT_EQ(red.at<cv::Vec3b>(3, 3), cv::Vec3b(0, 0, 255));
  ASSERT_TRUE(parseColour("#10a0ff"));
  EXPECT_EQ(*parseColour("#10a0ff"), cv::Vec3b(255, 160, 16));
  EXPECT_FALSE(parseColour("10a0ff"));
  EXPECT_FALSE(parseColour("#10a0fg"));
}

TEST(Textures, BoxAtlasGivesEveryFaceItsOwnPrint) {
  const cv::Mat atlas = makeBoxAtlas(TextureSpec("cardboard"), 5, {0.6, 0.4, 0.5}, 0.5);
  ASSERT_EQ(atlas.cols * 2, atlas.rows * 3);
  const int cell = atlas.rows / 2;
  std::vector<cv::Mat> faces;
  for (int k = 0; k < 6; ++k) {
    faces.push_back(grey(atlas(cv::Rect((k % 3) * cell, (k / 3) * cell, cell, cell))));
    EXPECT_GT(meanGradient(faces.back()), 1.0) << k;
  }
  for (int k = 1; k < 6; ++k)
    EXPECT_FALSE(equal(faces[0], faces[static_cast<std::size_t>(k)])) << k;
}

TEST(Textures, TileTexturesWrapWithoutSeams) {
  for (const char* kind : {"fabric", "skin"}) {
    const cv::Mat t = grey(makeTileTexture(TextureSpec(kind), 3, 0.5, 1.0));
    cv::Mat t32;
    t.convertTo(t32, CV_32F);
    // The step across the wrap-around is no larger than a typical step between neighbours.
    const double wrap = cv::mean(cv::abs(t32.col(0) - t32.col(t.cols - 1)))[0];
    const double inner = cv::mean(cv::abs(t32.col(t.cols / 2) - t32.col(t.cols / 2 + 1)))[0];
    EXPECT_LT(wrap, 3.0 * inner + 2.0) << kind;
  }
}

}  // namespace
}  // namespace tessera::synth
