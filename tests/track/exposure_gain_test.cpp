#include "slam/track/exposure_gain.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>

#include "slam/segment/frame_segmentation.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/joint_tracker.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

using core::SE3;
using core::Vec6;
using testing::translationError;

const testing::MultibodyPair& staticPair() {
  static const testing::MultibodyPair p =
      testing::renderMultibody(testing::sharedRenderer(), testing::staticScene());
  return p;
}

// The current frame's colour scaled by `exposure` (an auto-exposure step).
cv::Mat exposed(const cv::Mat& bgr, double exposure) {
  cv::Mat out;
  bgr.convertTo(out, CV_8UC3, exposure);
  return out;
}

TEST(ExposureGain, RecoversTheExposureStepOfARenderedPair) {
  const testing::MultibodyPair& p = staticPair();
  const TrackOptions o;
  const FramePyramid prev = FramePyramid::build(p.prev.bgr, p.prev.depth, p.K, o);
  // From the true motion and from a warm start 3 mm / 0.1 deg off (an odometry prior's error).
  const SE3 truth = p.cameraMotion();
  const SE3 off = SE3::exp((Vec6() << 0.003, 0, 0, 0, 0.0017, 0).finished()) * truth;
  for (double exposure : {1.0, 1.04, 0.95}) {
    const FramePyramid cur = FramePyramid::build(exposed(p.cur.bgr, exposure), p.cur.depth, p.K, o);
    for (const SE3& start : {truth, off}) {
      const ExposureGain g = estimateExposureGain(prev, cur, start, o);
      EXPECT_GT(g.samples, 500) << exposure;
      // 8-bit rounding of the scaled image: ~0.2 % on mid-grey pixels.
      EXPECT_NEAR(g.gain, 1.0 / exposure, 0.004) << exposure;
    }
  }
}

TEST(ExposureGain, TooFewPixelsGiveOneAndNoSamples) {
  const testing::MultibodyPair& p = staticPair();
  const TrackOptions o;
  const FramePyramid prev = FramePyramid::build(p.prev.bgr, p.prev.depth, p.K, o);
  const cv::Mat no_depth(p.cur.depth.size(), CV_32FC1, cv::Scalar(0.0f));
  const FramePyramid cur = FramePyramid::build(p.cur.bgr, no_depth, p.K, o);
  const ExposureGain g = estimateExposureGain(prev, cur, p.cameraMotion(), o);
  EXPECT_EQ(g.gain, 1.0);
  EXPECT_EQ(g.samples, 0);
  EXPECT_EQ(estimateExposureGain(FramePyramid(), cur, SE3(), o).samples, 0);
}

TEST(ExposureGain, AppliedGainScalesTheCurrentIntensitiesExceptAgainstAModel) {
  const testing::MultibodyPair& p = staticPair();
  const TrackOptions o;
  const FramePyramid prev = FramePyramid::build(p.prev.bgr, p.prev.depth, p.K, o);
  FramePyramid cur = FramePyramid::build(p.cur.bgr, p.cur.depth, p.K, o);
  const LevelPixels plain = collectPixels(prev.level(1), cur.level(1), cv::Mat(), false, o);
  cur.setExposureGain(0.9);
  for (int l = 0; l < cur.levels(); ++l) EXPECT_FLOAT_EQ(cur.level(l).exposure_gain, 0.9f);
  const LevelPixels scaled = collectPixels(prev.level(1), cur.level(1), cv::Mat(), false, o);
  ASSERT_EQ(plain.size(), scaled.size());
  for (int k = 0; k < plain.size(); k += 97) {
    EXPECT_FLOAT_EQ(scaled.intensity[k], 0.9f * plain.intensity[k]);
  }
  // A rendered model as the reference (grey_needs_depth): its colours are no one frame's.
  PyramidLevel model = prev.level(1);
  model.grey_needs_depth = true;
  const LevelPixels vs_model = collectPixels(model, cur.level(1), cv::Mat(), false, o);
  for (int k = 0; k < plain.size(); k += 97) {
    EXPECT_FLOAT_EQ(vs_model.intensity[k], plain.intensity[k]);
  }
}

// A wall 2 m ahead whose brightness ramps along x (light fall-off), the camera sliding 5 mm
// along it: the depth fixes only the wall's distance and tilt, the intensities the slide. A 2 %
// exposure step then reads as a slide (the ramp's brightness change of a few millimetres); with
// the gain compensated the slide is found.
struct RampWallPair {
  core::Intrinsics K = core::Intrinsics::preset("tum-ros-default");
  cv::Mat prev_grey, cur_grey, depth;
  SE3 T_prev_cur;
};

RampWallPair rampWallPair(double exposure) {
  RampWallPair p;
  const double z = 2.0, slide = 0.005;
  p.T_prev_cur = SE3::exp((Vec6() << slide, 0, 0, 0, 0, 0).finished());
  p.depth = cv::Mat(480, 640, CV_32FC1, cv::Scalar(static_cast<float>(z)));
  p.prev_grey.create(480, 640, CV_8UC1);
  p.cur_grey.create(480, 640, CV_8UC1);
  auto wall = [](double X, double Y) {
    return 0.2 + 0.2 * (X + 1.2) + 0.08 * std::sin(15 * X) * std::sin(15 * Y);
  };
  for (int v = 0; v < 480; ++v) {
    for (int u = 0; u < 640; ++u) {
      const double x = (u - p.K.cx) * z / p.K.fx, y = (v - p.K.cy) * z / p.K.fy;
      p.prev_grey.at<uint8_t>(v, u) = cv::saturate_cast<uint8_t>(255 * wall(x, y));
      p.cur_grey.at<uint8_t>(v, u) =
          cv::saturate_cast<uint8_t>(255 * exposure * wall(x + slide, y));
    }
  }
  return p;
}

TEST(ExposureGain, CompensationRemovesTheSlideAnExposureStepFakes) {
  TrackOptions o;
  o.estimate_gamma = false;
  auto slideError = [&](double exposure, bool compensate) {
    const RampWallPair p = rampWallPair(exposure);
    const FramePyramid prev = FramePyramid::build(p.prev_grey, p.depth, p.K, o);
    FramePyramid cur = FramePyramid::build(p.cur_grey, p.depth, p.K, o);
    if (compensate) {
      // From a warm start 1 mm off (a constant-velocity model or an odometry prior): measured
      // 0.12 mm off after the solve against 10.1 mm uncompensated. (From identity, 5 mm off,
      // the gain is 0.1 % further off and the slide 0.7 mm: the estimate needs a warm start.)
      const SE3 start = SE3::exp((Vec6() << -0.001, 0, 0, 0, 0, 0).finished()) * p.T_prev_cur;
      const ExposureGain g = estimateExposureGain(prev, cur, start, o);
      EXPECT_NEAR(g.gain, 1.0 / exposure, 0.002) << exposure;
      cur.setExposureGain(g.gain);
    }
    cv::Mat bgr;
    cv::cvtColor(p.cur_grey, bgr, cv::COLOR_GRAY2BGR);
    const segment::FrameSegmentation seg = segment::segmentFrame(bgr, p.depth, p.K);
    TrackInput in;
    in.prev = &prev;
    in.cur = &cur;
    in.segmentation = &seg;
    const TrackResult r = JointTracker(o).track(in);
    EXPECT_TRUE(r.valid) << r.message;
    return translationError(r.T_prev_cur, p.T_prev_cur);
  };
  const double same = slideError(1.0, false);
  const double stepped = slideError(1.02, false);
  const double compensated = slideError(1.02, true);
  EXPECT_LT(same, 0.0005);
  EXPECT_GT(stepped, same + 0.001) << "the step should read as a slide";
  EXPECT_LT(compensated, same + 0.0003) << stepped;
}

}  // namespace
}  // namespace tessera::track
