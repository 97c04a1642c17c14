// The overlay picture: right size, planes coloured, pixels without depth darkened.
#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/segment/segmentation_overlay.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

TEST(SegmentationOverlay, ColoursPlanesAndDarkensMissingDepth) {
  const core::Intrinsics K;
  testing::Rendering r = testing::render(testing::roomCorner(), K);
  r.depth(cv::Rect(600, 400, 40, 80)).setTo(0.0f);
  const cv::Mat bgr(r.depth.size(), CV_8UC3, cv::Scalar(200, 200, 200));
  const FrameSegmentation s = segmentFrame(bgr, r.depth, K);
  ASSERT_GE(s.planes.size(), 3u);
  const cv::Mat out = renderSegmentationOverlay(bgr, s);
  ASSERT_EQ(out.size(), bgr.size());
  ASSERT_EQ(out.type(), CV_8UC3);
  EXPECT_LT(out.at<cv::Vec3b>(470, 630)[0], 100) << "no depth: darkened";
  // Plane pixels away from borders and text take their plane's colour over the grey.
  int coloured = 0, plane_pixels = 0;
  for (int v = 60; v < 480; v += 7) {
    for (int u = 0; u < 640; u += 7) {
      const int l = s.segment_labels.at<int>(v, u);
      if (!s.isPlane(l)) continue;
      ++plane_pixels;
      coloured += out.at<cv::Vec3b>(v, u) != bgr.at<cv::Vec3b>(v, u);
    }
  }
  EXPECT_GT(coloured, 0.95 * plane_pixels);
  EXPECT_NE(planeColor(0), planeColor(1));
  EXPECT_NE(planeColor(1), planeColor(2));
  EXPECT_THROW(renderSegmentationOverlay(cv::Mat(10, 10, CV_8UC3), s), core::ParameterError);
  EXPECT_EQ(renderSegmentationOverlay(cv::Mat(), s).size(), bgr.size());
}

}  // namespace
}  // namespace tessera::segment
