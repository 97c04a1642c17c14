// The overlay picture: right size, planes coloured, pixels without depth darkened.
#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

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

TEST(SegmentationOverlay, GroupPanelAndPersistentIds) {
  const core::Intrinsics K;
  const testing::Rendering r = testing::render(testing::roomCorner(), K);
  const cv::Mat bgr(r.depth.size(), CV_8UC3, cv::Scalar(200, 200, 200));
  const FrameSegmentation s = segmentFrame(bgr, r.depth, K);
  const int P = static_cast<int>(s.planes.size());
  ASSERT_GE(P, 3);
  OverlayOptions o;
  for (int i = 0; i < P; ++i) o.plane_ids.push_back(40 + i);
  o.plane_groups.assign(P, 0);
  o.plane_groups[1] = 1;
  o.edges.push_back({0, 1, 0.0});
  const cv::Mat out = renderSegmentationOverlay(bgr, s, o);
  ASSERT_EQ(out.size(), cv::Size(2 * bgr.cols, bgr.rows));
  // A pixel deep inside plane 1 takes its persistent id's colour on the left and its group's
  // colour on the right (blended over the grey).
  cv::Mat mask = s.segment_labels == 1, dist;
  cv::distanceTransform(mask, dist, cv::DIST_L2, 3);
  cv::Point at;
  cv::minMaxLoc(dist, nullptr, nullptr, nullptr, &at);
  at += cv::Point(static_cast<int>(dist.at<float>(at) / 2), 0);  // off the label text
  auto closer = [](cv::Vec3b px, cv::Vec3b a, cv::Vec3b b) {
    return cv::norm(cv::Vec3d(px) - cv::Vec3d(a)) < cv::norm(cv::Vec3d(px) - cv::Vec3d(b));
  };
  EXPECT_TRUE(closer(out.at<cv::Vec3b>(at), planeColor(41), planeColor(1)));
  EXPECT_TRUE(closer(out.at<cv::Vec3b>(at + cv::Point(bgr.cols, 0)), groupColor(1), groupColor(0)));
  EXPECT_NE(groupColor(0), groupColor(1));
  o.plane_groups.pop_back();
  EXPECT_THROW(renderSegmentationOverlay(bgr, s, o), core::ParameterError);
}

}  // namespace
}  // namespace tessera::segment
