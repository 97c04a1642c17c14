#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "slam/render/look_at.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

using core::SE3;
using core::Vec3;
using core::Vec6;
using testing::rotationErrorDeg;
using testing::translationError;

TrackOptions tuned() {
  const char* y = std::getenv("TRACK_OPTIONS_YAML");
  return y ? TrackOptions::fromYaml(y) : TrackOptions();
}

render::Renderer& sharedRenderer() {
  static render::Renderer r;
  return r;
}

// The two-box scene at rest, the camera moving 2 cm and 1 deg.
testing::MultibodyScene staticScene() {
  testing::MultibodyScene s = testing::twoBoxScene();
  s.camera_cur =
      s.camera_prev * SE3::exp((Vec6() << 0.015, -0.008, 0.012, 0.006, 0.012, -0.004).finished());
  return s;
}

const testing::TrackCase& staticCase() {
  static const testing::TrackCase c = testing::makeTrackCase(sharedRenderer(), staticScene());
  return c;
}

const testing::TrackCase& bigBoxCase() {
  static const testing::TrackCase c =
      testing::makeTrackCase(sharedRenderer(), testing::bigBoxScene());
  return c;
}

std::string report(const testing::TrackCase& c, const TrackResult& r) {
  const SE3 truth = c.pair.cameraMotion();
  std::string s = "t err " + std::to_string(translationError(r.T_prev_cur, truth) * 1000) +
                  " mm, r err " + std::to_string(rotationErrorDeg(r.T_prev_cur, truth)) +
                  " deg, static share " + std::to_string(r.static_share) + ", GN " +
                  std::to_string(r.gauss_newton_iterations) + ", " + r.message + "\n";
  for (size_t i = 0; i < r.gamma.size(); ++i) {
    const int px =
        c.seg.isPlane(static_cast<int>(i))
            ? c.seg.planes[i].pixels
            : c.seg.superpixels[static_cast<size_t>(c.seg.superpixelIndex(static_cast<int>(i)))]
                  .pixels;
    if (c.seg.isPlane(static_cast<int>(i)) || px > 2000) {
      s += "  seg " + std::to_string(i) + (c.seg.isPlane(static_cast<int>(i)) ? " plane" : " sp") +
           " gt " + std::to_string(c.gt_body[i]) + " px " + std::to_string(px) + " gamma " +
           std::to_string(r.gamma[i]) + "\n";
    }
  }
  return s;
}

TEST(JointTracker, StaticSceneDenseStaticRecoversTheCameraMotion) {
  const testing::TrackCase& c = staticCase();
  TrackOptions o;
  o.estimate_gamma = false;
  JointTracker tracker(o);
  const TrackResult r = tracker.track(c.input());
  const SE3 truth = c.pair.cameraMotion();
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.001) << report(c, r);
  EXPECT_LT(rotationErrorDeg(r.T_prev_cur, truth), 0.05) << report(c, r);
  for (double g : r.gamma) EXPECT_EQ(g, 1.0);
  EXPECT_EQ(r.gamma.size(), static_cast<size_t>(c.seg.numSegments()));
  EXPECT_DOUBLE_EQ(r.static_share, 1.0);
}

TEST(JointTracker, StaticSceneJointKeepsEverythingStatic) {
  const testing::TrackCase& c = staticCase();
  JointTracker tracker(tuned());
  const TrackResult r = tracker.track(c.input());
  const SE3 truth = c.pair.cameraMotion();
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.001) << report(c, r);
  EXPECT_LT(rotationErrorDeg(r.T_prev_cur, truth), 0.05) << report(c, r);
  EXPECT_GT(r.static_share, 0.97) << report(c, r);
  EXPECT_GT(c.meanGamma(r, 0), 0.9) << report(c, r);
  EXPECT_GT(c.meanGamma(r, 1), 0.9) << report(c, r);
}

TEST(JointTracker, BigMovingBoxWithPriors) {
  const testing::TrackCase& c = bigBoxCase();
  ASSERT_GT(c.dynamic_share, 0.5);
  TrackInput in = c.input();
  in.priors = c.priors();
  const SE3 truth = c.pair.cameraMotion();
  in.odometry = SE3::exp((Vec6() << 0.004, 0.003, -0.003, 0.003, -0.004, 0.002).finished()) * truth;
  in.initial = *in.odometry;
  JointTracker tracker(tuned());
  const TrackResult r = tracker.track(in);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.003) << report(c, r);
  EXPECT_LT(rotationErrorDeg(r.T_prev_cur, truth), 0.1) << report(c, r);
  for (size_t i = 0; i < c.seg.planes.size(); ++i) {
    if (c.gt_body[i] == 1) {
      EXPECT_LT(r.gamma[i], 0.5) << i << "\n" << report(c, r);
    }
    if (c.gt_body[i] == 0) {
      EXPECT_GE(r.gamma[i], 0.5) << i << "\n" << report(c, r);
    }
  }
}

TEST(JointTracker, BigMovingBoxWithoutPriors) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = c.input();
  const SE3 truth = c.pair.cameraMotion();
  in.initial = SE3::exp((Vec6() << 0.004, 0.003, -0.003, 0.003, -0.004, 0.002).finished()) * truth;
  JointTracker tracker(tuned());
  const TrackResult r = tracker.track(in);
  std::cout << "without priors: " << report(c, r);
}

}  // namespace
}  // namespace tessera::track
