// The label convention (docs/labels.md) and persistent body track ids.
#include <gtest/gtest.h>

#include <cmath>

#include "slam/core/error.h"
#include "slam/system/body_tracks.h"
#include "slam/system/frame_labels.h"

namespace tessera::system {
namespace {

// 2 planes (0, 1) and 2 super-pixels (segments 2, 3) on a 4x2 image; one pixel without depth.
segment::FrameSegmentation tinySegmentation() {
  segment::FrameSegmentation s;
  s.planes.resize(2);
  s.planes[0].pixels = 2;
  s.planes[1].pixels = 2;
  s.superpixels.resize(2);
  s.segment_labels = (cv::Mat_<int>(2, 4) << 0, 0, 1, 1, 2, 3, 3, -1);
  return s;
}

TEST(FrameLabels, StaticDynamicPlanarNonPlanarAndNoDepth) {
  const segment::FrameSegmentation s = tinySegmentation();
  // Plane 0 static, plane 1 dynamic with track 7, super-pixel 2 static, super-pixel 3 dynamic.
  const cv::Mat l = labelsFromGamma(s, {0.9, 0.1, 0.5, 0.49}, 0.5, {0, 7});
  ASSERT_EQ(l.type(), CV_16UC1);
  const cv::Mat expected = (cv::Mat_<std::uint16_t>(2, 4) << 0, 0, 7, 7, 0, 65534, 65534, 65535);
  EXPECT_EQ(cv::countNonZero(l != expected), 0);
}

TEST(FrameLabels, DynamicPlaneWithoutTrackIsNonPlanarDynamic) {
  const segment::FrameSegmentation s = tinySegmentation();
  const cv::Mat l = labelsFromGamma(s, {0.0, 0.0, 1.0, 1.0}, 0.5, {0, 0});
  EXPECT_EQ(l.at<std::uint16_t>(0, 0), 65534);
  EXPECT_EQ(l.at<std::uint16_t>(0, 2), 65534);
}

TEST(FrameLabels, SizeMismatchIsAnError) {
  const segment::FrameSegmentation s = tinySegmentation();
  EXPECT_THROW(labelsFromGamma(s, {1.0, 1.0}, 0.5, {0, 0}), core::ParameterError);
  EXPECT_THROW(labelsFromGamma(s, {1, 1, 1, 1}, 0.5, {0}), core::ParameterError);
}

TEST(FrameLabels, StaticLabelsMarkInvalidDepth) {
  const float nan = std::nanf("");
  const cv::Mat d = (cv::Mat_<float>(1, 5) << 1.5f, 0.f, nan, -1.f, 3.f);
  const cv::Mat l = staticLabels(d);
  const cv::Mat expected = (cv::Mat_<std::uint16_t>(1, 5) << 0, 65535, 65535, 65535, 0);
  EXPECT_EQ(cv::countNonZero(l != expected), 0);
}

// A frame not measured (a repeated image) keeps the last labels where both frames have depth.
TEST(FrameLabels, RepeatedLabelsKeepThePreviousWhereBothHaveDepth) {
  const cv::Mat previous = (cv::Mat_<std::uint16_t>(1, 5) << 7, 65534, 65535, 0, 7);
  const cv::Mat d = (cv::Mat_<float>(1, 5) << 1.5f, 2.f, 1.f, 0.f, 3.f);
  const cv::Mat l = repeatedLabels(previous, d);
  // Pixel 2 had no depth before (static: not judged), pixel 3 has none now.
  const cv::Mat expected = (cv::Mat_<std::uint16_t>(1, 5) << 7, 65534, 0, 65535, 7);
  EXPECT_EQ(cv::countNonZero(l != expected), 0);
  // Without usable previous labels: the static-world labels.
  for (const cv::Mat& bad : {cv::Mat(), cv::Mat(cv::Mat_<std::uint16_t>(1, 4, 7)),
                             cv::Mat(cv::Mat_<float>(1, 5, 7.f))}) {
    EXPECT_EQ(cv::countNonZero(repeatedLabels(bad, d) != staticLabels(d)), 0);
  }
}

TEST(BodyTrackIds, IdsPersistThroughPlaneIdsAndNewBodiesGetNewIds) {
  BodyTrackIds t;
  // Frame 1: planes with persistent ids 10, 11 form dynamic body 0; plane 12 static.
  std::vector<int> ids = t.update({10, 11, 12}, {0, 0, 1}, {true, true, false}, {500, 300, 900});
  EXPECT_EQ(ids, (std::vector<int>{1, 1, 0}));
  // Frame 2: plane 11 lost, a new plane 13 joins the body; a second dynamic body (plane 14).
  ids = t.update({10, 13, 12, 14}, {0, 0, 1, 2}, {true, true, false, true}, {500, 200, 900, 100});
  EXPECT_EQ(ids, (std::vector<int>{1, 1, 0, 2}));
  // Frame 3: the box stopped (static), then frame 4 it moves again with plane 13 only.
  ids = t.update({10, 13, 12}, {0, 0, 1}, {false, false, false}, {500, 200, 900});
  EXPECT_EQ(ids, (std::vector<int>{0, 0, 0}));
  ids = t.update({13}, {0}, {true}, {200});
  EXPECT_EQ(ids, (std::vector<int>{1}));
  EXPECT_EQ(t.count(), 2);
}

TEST(BodyTrackIds, TwoBodiesClaimingOneIdTheLargerKeepsIt) {
  BodyTrackIds t;
  t.update({1, 2}, {0, 0}, {true, true}, {100, 100});
  // The body splits: planes 1 and 2 in different bodies; plane 2's body is larger.
  const std::vector<int> ids = t.update({1, 2}, {0, 1}, {true, true}, {100, 400});
  EXPECT_EQ(ids[1], 1);
  EXPECT_EQ(ids[0], 2);
}

TEST(BodyTrackIds, PlanesWithoutBodyAreTheirOwnBody) {
  BodyTrackIds t;
  const std::vector<int> ids = t.update({5, 6}, {-1, -1}, {true, true}, {10, 20});
  EXPECT_EQ(ids, (std::vector<int>{2, 1}));  // larger first
}

}  // namespace
}  // namespace tessera::system
