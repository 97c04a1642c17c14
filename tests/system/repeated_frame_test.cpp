// Bit-for-bit image equality and the repeated-frame detector (SystemOptions::skip_repeated_frames).
#include "slam/system/repeated_frame.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::system {
namespace {

TEST(SameImage, EqualOnlyWhenEveryByteIs) {
  cv::Mat a(4, 6, CV_8UC3);
  cv::randu(a, 0, 256);
  EXPECT_TRUE(sameImage(a, a.clone()));
  cv::Mat b = a.clone();
  b.at<cv::Vec3b>(3, 5)[2] ^= 1;  // the last byte
  EXPECT_FALSE(sameImage(a, b));
  // Size, type and emptiness.
  EXPECT_FALSE(sameImage(a, a.colRange(0, 5).clone()));
  EXPECT_FALSE(
      sameImage(cv::Mat(2, 2, CV_32FC1, cv::Scalar(0)), cv::Mat(2, 2, CV_32SC1, cv::Scalar(0))));
  EXPECT_FALSE(sameImage(cv::Mat(), cv::Mat()));
  EXPECT_FALSE(sameImage(a, cv::Mat()));
}

TEST(SameImage, ComparesViewsByTheirPixelsNotTheirPadding) {
  cv::Mat big(6, 8, CV_32FC1);
  cv::randu(big, 0.f, 4.f);
  const cv::Mat view = big(cv::Rect(1, 1, 5, 4));  // not continuous
  ASSERT_FALSE(view.isContinuous());
  const cv::Mat copy = view.clone();
  EXPECT_TRUE(sameImage(view, copy));
  big.at<float>(0, 0) = -1.f;  // outside the view: still equal
  EXPECT_TRUE(sameImage(view, copy));
  big.at<float>(3, 5) = std::nextafter(big.at<float>(3, 5), 10.f);  // inside, one ulp
  EXPECT_FALSE(sameImage(view, copy));
}

TEST(RepeatedFrameDetector, SaysWhichImageRepeatsThePreviousCall) {
  cv::Mat bgr(3, 4, CV_8UC3), depth(3, 4, CV_32FC1);
  cv::randu(bgr, 0, 256);
  cv::randu(depth, 0.5f, 4.f);
  const cv::Mat bgr2 = bgr + cv::Scalar(1, 1, 1), depth2 = depth + 0.01f;
  RepeatedFrameDetector d;
  EXPECT_EQ(d.next(bgr, depth), Repeat::kNone);  // nothing before the first frame
  EXPECT_EQ(d.next(bgr, depth), Repeat::kBoth);
  EXPECT_EQ(d.next(bgr, depth2), Repeat::kColour);
  EXPECT_EQ(d.next(bgr2, depth2), Repeat::kDepth);
  EXPECT_EQ(d.next(bgr, depth), Repeat::kNone);
  // It keeps copies: a caller reusing its buffers does not fake a repeat.
  cv::Mat buffer_bgr = bgr2.clone(), buffer_depth = depth2.clone();
  EXPECT_EQ(d.next(buffer_bgr, buffer_depth), Repeat::kNone);
  bgr.copyTo(buffer_bgr);
  depth.copyTo(buffer_depth);
  EXPECT_EQ(d.next(buffer_bgr, buffer_depth), Repeat::kNone);
  EXPECT_STREQ(repeatName(Repeat::kBoth), "colour+depth");
  EXPECT_STREQ(repeatName(Repeat::kColour), "colour");
  EXPECT_STREQ(repeatName(Repeat::kDepth), "depth");
  EXPECT_STREQ(repeatName(Repeat::kNone), "");
}

}  // namespace
}  // namespace tessera::system
