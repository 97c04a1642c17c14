#include "slam/track/exposure_gain.h"

#include <gtest/gtest.h>

#include "slam/segment/frame_segmentation.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/joint_tracker.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

using core::SE3;
using core::Vec6;
using testing::translationError;

render::Renderer& sharedRenderer() {
  static render::Renderer r;
  return r;
}

// The two-box scene at rest, the camera moving 2 cm and 1 deg.
const testing::MultibodyPair& staticPair() {
  static const testing::MultibodyPair p = [] {
    testing::MultibodyScene s = testing::twoBoxScene();
    s.camera_cur =
        s.camera_prev * SE3::exp((Vec6() << 0.015, -0.008, 0.012, 0.006, 0.012, -0.004).finished());
    return testing::renderMultibody(sharedRenderer(), s);
  }();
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

// With the gain applied the solve does not see an exposure step: it ends where the same pair
// without the step ends. (This pair's geometry fixes the motion on its own; the drift an
// uncompensated exposure walk causes where the photometric term carries the motion is measured
// on the rendered `static` preset, docs/track.md "Session 15".)
TEST(ExposureGain, CompensatedSolveIgnoresAnExposureStep) {
  const testing::MultibodyPair& p = staticPair();
  TrackOptions o;
  o.estimate_gamma = false;
  const FramePyramid prev = FramePyramid::build(p.prev.bgr, p.prev.depth, p.K, o);
  const segment::FrameSegmentation seg = segment::segmentFrame(p.cur.bgr, p.cur.depth, p.K);
  auto solve = [&](const FramePyramid& cur) {
    TrackInput in;
    in.prev = &prev;
    in.cur = &cur;
    in.segmentation = &seg;
    JointTracker tracker(o);
    const TrackResult r = tracker.track(in);
    EXPECT_TRUE(r.valid) << r.message;
    return r.T_prev_cur;
  };
  const SE3 start = SE3::exp((Vec6() << 0.003, 0, 0, 0, 0.0017, 0).finished()) * p.cameraMotion();
  FramePyramid same = FramePyramid::build(p.cur.bgr, p.cur.depth, p.K, o);
  same.setExposureGain(estimateExposureGain(prev, same, start, o).gain);
  const SE3 reference = solve(same);
  EXPECT_LT(translationError(reference, p.cameraMotion()), 0.001);
  for (double exposure : {0.97, 1.02, 1.05}) {
    FramePyramid cur = FramePyramid::build(exposed(p.cur.bgr, exposure), p.cur.depth, p.K, o);
    cur.setExposureGain(estimateExposureGain(prev, cur, start, o).gain);
    EXPECT_LT(translationError(solve(cur), reference), 5e-5) << exposure;
  }
}

}  // namespace
}  // namespace tessera::track
