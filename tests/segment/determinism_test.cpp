// The same input gives bit-identical output: twice in a row, with 1 or 2 OpenCV threads, and
// with the parallel loops switched off.
#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core.hpp>

#include "slam/segment/frame_segmentation.h"
#include "slam/segment/frame_segmenter.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

bool sameBits(const cv::Mat& a, const cv::Mat& b) {
  return a.size() == b.size() && a.type() == b.type() &&
         std::memcmp(a.data, b.data, a.total() * a.elemSize()) == 0;
}

template <typename T>
bool sameBits(const T& a, const T& b) {
  return std::memcmp(&a, &b, sizeof(T)) == 0;
}

void expectIdentical(const FrameSegmentation& a, const FrameSegmentation& b) {
  ASSERT_EQ(a.planes.size(), b.planes.size());
  for (std::size_t i = 0; i < a.planes.size(); ++i) {
    EXPECT_TRUE(sameBits(a.planes[i].normal, b.planes[i].normal)) << "plane " << i;
    EXPECT_TRUE(sameBits(a.planes[i].d, b.planes[i].d));
    EXPECT_TRUE(sameBits(a.planes[i].mse, b.planes[i].mse));
    EXPECT_TRUE(sameBits(a.planes[i].covariance, b.planes[i].covariance));
    EXPECT_EQ(a.planes[i].pixels, b.planes[i].pixels);
  }
  ASSERT_EQ(a.superpixels.size(), b.superpixels.size());
  for (std::size_t i = 0; i < a.superpixels.size(); ++i) {
    EXPECT_TRUE(sameBits(a.superpixels[i].centroid, b.superpixels[i].centroid)) << "sp " << i;
    EXPECT_EQ(a.superpixels[i].pixels, b.superpixels[i].pixels);
  }
  EXPECT_TRUE(sameBits(a.segment_labels, b.segment_labels));
  ASSERT_EQ(a.plane_graph.edges.size(), b.plane_graph.edges.size());
  ASSERT_EQ(a.superpixel_graph.edges.size(), b.superpixel_graph.edges.size());
  for (std::size_t i = 0; i < a.superpixel_graph.edges.size(); ++i) {
    EXPECT_EQ(a.superpixel_graph.edges[i].border, b.superpixel_graph.edges[i].border);
    EXPECT_TRUE(
        sameBits(a.superpixel_graph.edges[i].median_gap, b.superpixel_graph.edges[i].median_gap));
  }
}

class SegmentDeterminism : public ::testing::Test {
 protected:
  void SetUp() override {
    threads_ = cv::getNumThreads();
    testing::Rendering r = testing::render(testing::boxOnFloor(), K_);
    testing::degrade(r, {});
    depth_ = r.depth;
    // Some colour structure for the super-pixels.
    bgr_.create(depth_.size(), CV_8UC3);
    for (int v = 0; v < bgr_.rows; ++v) {
      for (int u = 0; u < bgr_.cols; ++u) {
        bgr_.at<cv::Vec3b>(v, u) = cv::Vec3b(u % 256, v % 256, (u * v) % 256);
      }
    }
  }
  void TearDown() override { cv::setNumThreads(threads_); }

  core::Intrinsics K_;
  cv::Mat depth_, bgr_;
  int threads_ = 1;
};

TEST_F(SegmentDeterminism, SameBitsTwice) {
  const FrameSegmentation a = segmentFrame(bgr_, depth_, K_);
  const FrameSegmentation b = segmentFrame(bgr_, depth_, K_);
  expectIdentical(a, b);
}

TEST_F(SegmentDeterminism, SameBitsForAnyThreadCount) {
  cv::setNumThreads(1);
  const FrameSegmentation one = segmentFrame(bgr_, depth_, K_);
  cv::setNumThreads(2);
  const FrameSegmentation two = segmentFrame(bgr_, depth_, K_);
  cv::setNumThreads(8);
  const FrameSegmentation eight = segmentFrame(bgr_, depth_, K_);
  SegmentOptions serial;
  serial.parallel = false;
  const FrameSegmentation none = segmentFrame(bgr_, depth_, K_, serial);
  expectIdentical(one, two);
  expectIdentical(one, eight);
  expectIdentical(one, none);
}

TEST_F(SegmentDeterminism, ReusedSegmenterKeepsNoStateBetweenFrames) {
  // Frames of different content and size through one segmenter and one output: each result
  // equals a fresh segmentFrame() of that frame (buffers are reused, nothing else carries over).
  testing::Rendering corner = testing::render(testing::roomCorner(), K_);
  testing::degrade(corner, {});
  const core::Intrinsics qvga = K_.scaled(0.5);
  testing::Rendering small = testing::render(testing::twoParallelPlanes(), qvga);
  const cv::Mat empty_depth(K_.height, K_.width, CV_32FC1, cv::Scalar(0));
  FrameSegmenter segmenter;
  FrameSegmentation out;
  for (int round = 0; round < 2; ++round) {
    segmenter.segment(bgr_, depth_, K_, out);
    expectIdentical(out, segmentFrame(bgr_, depth_, K_));
    segmenter.segment(cv::Mat(), corner.depth, K_, out);
    expectIdentical(out, segmentFrame(cv::Mat(), corner.depth, K_));
    segmenter.segment(cv::Mat(), small.depth, qvga, out);
    expectIdentical(out, segmentFrame(cv::Mat(), small.depth, qvga));
    segmenter.segment(cv::Mat(), empty_depth, K_, out);
    expectIdentical(out, segmentFrame(cv::Mat(), empty_depth, K_));
  }
  // The output keeps its label buffer when the size does not change.
  segmenter.segment(bgr_, depth_, K_, out);
  const uchar* data = out.segment_labels.data;
  segmenter.segment(cv::Mat(), corner.depth, K_, out);
  EXPECT_EQ(out.segment_labels.data, data);
}

}  // namespace
}  // namespace tessera::segment
