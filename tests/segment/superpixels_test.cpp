// Super-pixels cover exactly the valid pixels on no plane, are compact and follow colour.
#include "slam/segment/superpixels.h"

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/segment/frame_segmentation.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

// A box scene with a curved "person" (a cylinder of bumps) that no plane can take.
struct Clutter {
  core::Intrinsics K;
  cv::Mat depth, bgr;
  Clutter() {
    testing::Rendering r = testing::render(testing::boxOnFloor(), K);
    testing::degrade(r, {});
    depth = r.depth;
    bgr = cv::Mat(depth.size(), CV_8UC3, cv::Scalar(90, 120, 150));
    for (int v = 60; v < 420; ++v) {
      for (int u = 440; u < 560; ++u) {
        const double x = (u - 500) / 60.0;
        depth.at<float>(v, u) = static_cast<float>(
            1.6 - 0.25 * std::sqrt(std::max(0.0, 1 - x * x)) + 0.01 * std::sin(v * 0.5));
        // Two colours: super-pixels should not mix them.
        bgr.at<cv::Vec3b>(v, u) = v < 240 ? cv::Vec3b(20, 20, 230) : cv::Vec3b(230, 40, 20);
      }
    }
  }
};

TEST(Superpixels, CoverExactlyTheValidNonPlanarPixels) {
  const Clutter c;
  const FrameSegmentation s = segmentFrame(c.bgr, c.depth, c.K);
  ASSERT_GT(s.superpixels.size(), 10u);
  const int P = static_cast<int>(s.planes.size());
  std::vector<int> count(s.superpixels.size(), 0);
  int planar = 0;
  for (int v = 0; v < c.depth.rows; ++v) {
    for (int u = 0; u < c.depth.cols; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      ASSERT_EQ(l >= 0, c.depth.at<float>(v, u) > 0.0f) << u << "," << v;
      if (l >= P) ++count[l - P];
      if (l >= 0 && l < P) ++planar;
    }
  }
  EXPECT_EQ(planar, s.planar_pixels);
  int total = 0;
  for (std::size_t i = 0; i < s.superpixels.size(); ++i) {
    EXPECT_EQ(count[i], s.superpixels[i].pixels) << "super-pixel " << i;
    EXPECT_GT(count[i], 0);
    total += count[i];
  }
  EXPECT_EQ(total + s.planar_pixels, s.valid_pixels);
}

TEST(Superpixels, AreCompactAndFollowColourEdges) {
  const Clutter c;
  const FrameSegmentation s = segmentFrame(c.bgr, c.depth, c.K);
  const int P = static_cast<int>(s.planes.size());
  // The cylinder (120 x 360 px) is cut into cells of about 16 px: tens of super-pixels.
  std::vector<int> in_cylinder;
  std::vector<std::array<int, 4>> box(s.superpixels.size(), {10000, 10000, -1, -1});
  std::vector<std::array<int, 2>> colours(s.superpixels.size(), {0, 0});
  for (int v = 60; v < 420; ++v) {
    for (int u = 440; u < 560; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      if (l < P) continue;
      auto& b = box[l - P];
      b = {std::min(b[0], u), std::min(b[1], v), std::max(b[2], u), std::max(b[3], v)};
      ++colours[l - P][v < 240 ? 0 : 1];
    }
  }
  int cylinder_sps = 0;
  for (std::size_t i = 0; i < box.size(); ++i) {
    if (box[i][2] < 0) continue;
    ++cylinder_sps;
    EXPECT_LE(box[i][2] - box[i][0], 48) << "super-pixel " << i << " is not compact";
    EXPECT_LE(box[i][3] - box[i][1], 48) << "super-pixel " << i << " is not compact";
    const int mixed = std::min(colours[i][0], colours[i][1]);
    const int size = colours[i][0] + colours[i][1];
    EXPECT_LE(mixed, std::max(4.0, 0.1 * size))
        << "super-pixel " << i << " (" << size << " px) straddles the colour edge";
  }
  EXPECT_GT(cylinder_sps, 40);
  EXPECT_LT(cylinder_sps, 400);
}

TEST(Superpixels, DepthOnlyWithoutColour) {
  const Clutter c;
  const FrameSegmentation s = segmentFrame(cv::Mat(), c.depth, c.K);
  EXPECT_GT(s.superpixels.size(), 10u);
  for (const Superpixel& sp : s.superpixels) EXPECT_EQ(sp.mean_bgr, cv::Vec3d(0, 0, 0));
}

TEST(Superpixels, StatisticsMatchThePixels) {
  const Clutter c;
  const FrameSegmentation s = segmentFrame(c.bgr, c.depth, c.K);
  const int P = static_cast<int>(s.planes.size());
  std::vector<double> zsum(s.superpixels.size(), 0.0), usum(s.superpixels.size(), 0.0);
  for (int v = 0; v < c.depth.rows; ++v) {
    for (int u = 0; u < c.depth.cols; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      if (l < P) continue;
      zsum[l - P] += c.depth.at<float>(v, u);
      usum[l - P] += u;
    }
  }
  for (std::size_t i = 0; i < s.superpixels.size(); ++i) {
    const Superpixel& sp = s.superpixels[i];
    EXPECT_NEAR(sp.mean_depth, zsum[i] / sp.pixels, 1e-4);
    EXPECT_NEAR(sp.centroid.z(), sp.mean_depth, 1e-9);
    EXPECT_NEAR(sp.image_centroid.x(), usum[i] / sp.pixels, 1e-3);
  }
}

TEST(Superpixels, RejectsMismatchedLabels) {
  const Clutter c;
  const OrganizedCloud cloud = backProjectDepth(c.depth, c.K);
  EXPECT_THROW(computeSuperpixels(c.bgr, cloud, cv::Mat(10, 10, CV_32SC1), {}),
               core::ParameterError);
}

}  // namespace
}  // namespace tessera::segment
