// Degenerate and malformed inputs: no crash, typed errors with clear messages.
#include <gtest/gtest.h>

#include <limits>

#include "slam/core/error.h"
#include "slam/segment/frame_segmentation.h"

namespace tessera::segment {
namespace {

core::Intrinsics vga() { return core::Intrinsics{}; }

cv::Mat frontoParallel(float z) { return cv::Mat(480, 640, CV_32FC1, cv::Scalar(z)); }

void expectConsistent(const FrameSegmentation& s, const cv::Mat& depth) {
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      const float z = depth.at<float>(v, u);
      const bool valid = z > 0.0f && std::isfinite(z);
      const int l = s.segment_labels.at<int>(v, u);
      ASSERT_EQ(valid, l >= 0) << "pixel " << u << "," << v;
      ASSERT_LT(l, s.numSegments());
    }
  }
}

TEST(SegmentBadInput, NoValidDepthGivesNoSegments) {
  const cv::Mat depth = frontoParallel(0.0f);
  const FrameSegmentation s = segmentFrame(cv::Mat(), depth, vga());
  EXPECT_TRUE(s.planes.empty());
  EXPECT_TRUE(s.superpixels.empty());
  EXPECT_TRUE(s.plane_graph.edges.empty());
  EXPECT_TRUE(s.superpixel_graph.edges.empty());
  EXPECT_EQ(s.valid_pixels, 0);
  EXPECT_EQ(s.planarShare(), 0.0);
  expectConsistent(s, depth);
}

TEST(SegmentBadInput, NanAndInfiniteDepthAreInvalid) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  const FrameSegmentation all_nan = segmentFrame(cv::Mat(), frontoParallel(nan), vga());
  EXPECT_TRUE(all_nan.planes.empty());
  EXPECT_EQ(all_nan.valid_pixels, 0);
  // Half a plane, half NaN / inf / negative: the valid half is one plane, the rest nothing.
  cv::Mat depth = frontoParallel(1.5f);
  depth(cv::Rect(0, 0, 320, 480)).setTo(nan);
  depth(cv::Rect(0, 0, 320, 100)).setTo(inf);
  depth(cv::Rect(0, 100, 320, 50)).setTo(-1.0f);
  const FrameSegmentation s = segmentFrame(cv::Mat(), depth, vga());
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.valid_pixels, 320 * 480);
  EXPECT_EQ(s.planes[0].pixels, 320 * 480);
  expectConsistent(s, depth);
}

TEST(SegmentBadInput, OnePlaneFillingTheImage) {
  // A tilted plane in front of the camera over the whole image: one plane, every pixel on it.
  const core::Intrinsics K = vga();
  cv::Mat depth(480, 640, CV_32FC1);
  const core::Vec3 n = core::Vec3(0.3, 0.2, -1.0).normalized();
  const double d = 1.8;
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const core::Vec3 ray((u - K.cx) / K.fx, (v - K.cy) / K.fy, 1.0);
      depth.at<float>(v, u) = static_cast<float>(-d / n.dot(ray));
    }
  }
  const FrameSegmentation s = segmentFrame(cv::Mat(), depth, K);
  ASSERT_EQ(s.planes.size(), 1u);
  EXPECT_EQ(s.planes[0].pixels, 640 * 480);
  EXPECT_TRUE(s.superpixels.empty());
  EXPECT_GT(s.planes[0].normal.dot(n), 1.0 - 1e-6);
  EXPECT_NEAR(s.planes[0].d, d, 1e-4);
  expectConsistent(s, depth);
}

TEST(SegmentBadInput, RoughSurfaceGivesSuperpixelsOnly) {
  // Depth with 2 cm of white noise at 1 m fails every block's MSE test (T_mse allows 6.6 mm
  // RMS there): no plane, the whole image in super-pixels. (A smooth curved surface is another
  // matter: PEAC, like any block-merging extractor, tiles it with locally planar patches.)
  const core::Intrinsics K = vga();
  cv::Mat depth(480, 640, CV_32FC1);
  cv::RNG rng(11);
  rng.fill(depth, cv::RNG::NORMAL, 1.0, 0.02);
  const FrameSegmentation s = segmentFrame(cv::Mat(), depth, K);
  EXPECT_TRUE(s.planes.empty());
  EXPECT_GT(s.superpixels.size(), 500u);
  EXPECT_TRUE(s.plane_graph.edges.empty());
  EXPECT_GT(s.superpixel_graph.edges.size(), s.superpixels.size());
  expectConsistent(s, depth);
}

TEST(SegmentBadInput, WrongSizeTypeOrOptionsAreClearErrors) {
  const core::Intrinsics K = vga();
  const cv::Mat small(240, 320, CV_32FC1, cv::Scalar(1.0f));
  try {
    segmentFrame(cv::Mat(), small, K);
    FAIL() << "expected core::ParameterError";
  } catch (const core::ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("320x240"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("640x480"), std::string::npos) << e.what();
  }
  EXPECT_THROW(extractPlanes(small, K), core::ParameterError);
  const cv::Mat raw(480, 640, CV_16UC1, cv::Scalar(5000));
  EXPECT_THROW(segmentFrame(cv::Mat(), raw, K), core::ParameterError);
  EXPECT_THROW(segmentFrame(cv::Mat(), cv::Mat(), K), core::ParameterError);
  const cv::Mat depth = frontoParallel(1.0f);
  EXPECT_THROW(segmentFrame(cv::Mat(240, 320, CV_8UC3), depth, K), core::ParameterError);
  EXPECT_THROW(segmentFrame(cv::Mat(480, 640, CV_8UC1), depth, K), core::ParameterError);
  core::Intrinsics bad = K;
  bad.fx = 0;
  EXPECT_THROW(segmentFrame(cv::Mat(), depth, bad), core::ParameterError);
  SegmentOptions o;
  o.block_size = 0;
  EXPECT_THROW(segmentFrame(cv::Mat(), depth, K, o), core::ParameterError);
}

TEST(SegmentBadInput, TinyImagesWork) {
  // Smaller than a block: the grid degenerates to one block, nothing breaks.
  core::Intrinsics K;
  K.width = 7;
  K.height = 5;
  K.cx = 3;
  K.cy = 2;
  const cv::Mat depth(5, 7, CV_32FC1, cv::Scalar(1.0f));
  const FrameSegmentation s = segmentFrame(cv::Mat(5, 7, CV_8UC3, cv::Scalar(1, 2, 3)), depth, K);
  expectConsistent(s, depth);
  EXPECT_EQ(s.valid_pixels, 35);
}

}  // namespace
}  // namespace tessera::segment
