// Multi-frame motion evidence per plane track (slam/system/plane_motion_history.h): a plane
// that stays put in the world accumulates a small d^2 whatever the camera does, a plane moving
// 3 mm per frame (invisible in one frame pair at a 2.5 mm floor) accumulates a large one, and a
// track that is not observed loses its history.
#include "slam/system/plane_motion_history.h"

#include <gtest/gtest.h>

#include <cmath>

namespace tessera::system {
namespace {

core::SE3 camera(int k) {
  // A camera moving forward 2 cm and turning 0.5 deg per frame.
  const double a = 0.5 * k * M_PI / 180.0;
  core::Mat3 R;
  R << std::cos(a), 0, std::sin(a), 0, 1, 0, -std::sin(a), 0, std::cos(a);
  return core::SE3(R, core::Vec3(0.0, 0.0, 0.02 * k));
}

// Egocentric motion of a body whose world pose moves by `object_step` per frame:
// T_b = C_{k-1}^-1 O_{k-1} O_k^-1 C_k with O_k = object_step^k.
core::SE3 bodyMotion(int k, const core::SE3& object_step) {
  core::SE3 O_prev, O_cur;
  for (int i = 0; i < k - 1; ++i) O_prev = object_step * O_prev;
  O_cur = object_step * O_prev;
  return camera(k - 1).inverse() * O_prev * O_cur.inverse() * camera(k);
}

struct TrackRun {
  PlaneMotionHistory::Evidence run(const core::SE3& object_step, int frames, double sigma = 0.001) {
    PlaneMotionHistory h;
    const core::Vec3 centroid_cam(0.2, -0.1, 2.5);
    core::Mat6 cov = core::Mat6::Zero();
    cov.topLeftCorner<3, 3>() = sigma * sigma * core::Mat3::Identity();
    // No rotation uncertainty: the centroid covariance is then exactly sigma^2 + floor^2.
    for (int k = 1; k <= frames; ++k) {
      const core::SE3 Tc = camera(k - 1).inverse() * camera(k);
      const core::SE3 Tb = bodyMotion(k, object_step);
      h.update({{7, Tb, cov, Tb * centroid_cam}}, camera(k - 1), Tc);
    }
    return h.evidence(7, camera(frames) * centroid_cam);
  }
};

TEST(PlaneMotionHistory, StaticPlaneStaysSmallMovingPlaneGrows) {
  TrackRun r;
  const PlaneMotionHistory::Evidence still = r.run(core::SE3(), 30);
  EXPECT_EQ(still.frames, 15);  // the default window
  EXPECT_NEAR(still.displacement, 0.0, 1e-9);
  EXPECT_NEAR(still.d2, 0.0, 1e-9);

  // 3 mm per frame along x: 15 frames -> 4.5 cm against sqrt(15) x (1 mm + 2.5 mm floor).
  const core::SE3 step(core::Mat3::Identity(), core::Vec3(0.003, 0, 0));
  const PlaneMotionHistory::Evidence moving = r.run(step, 30);
  EXPECT_NEAR(moving.displacement, 0.045, 1e-6);
  const double var = 15 * (0.001 * 0.001 + 0.0025 * 0.0025);
  EXPECT_NEAR(moving.d2, 0.045 * 0.045 / var, 1e-3);
  EXPECT_GT(moving.d2, 16.0);
  // One frame of the same motion is within 1.2 sigma: not separable from a frame pair alone.
  const PlaneMotionHistory::Evidence one = r.run(step, 1);
  EXPECT_EQ(one.frames, 1);
  EXPECT_LT(one.d2, 1.5);
}

TEST(PlaneMotionHistory, UnobservedOrUnmeasuredTracksLoseTheirHistory) {
  PlaneMotionHistory h;
  core::Mat6 cov = 1e-6 * core::Mat6::Identity();
  const core::SE3 I;
  h.update({{1, I, cov, core::Vec3(0, 0, 2)}, {2, I, cov, core::Vec3(0, 0, 2)}}, I, I);
  h.update({{1, I, cov, core::Vec3(0, 0, 2)}}, I, I);
  EXPECT_EQ(h.evidence(1, core::Vec3(0, 0, 2)).frames, 2);
  EXPECT_EQ(h.evidence(2, core::Vec3(0, 0, 2)).frames, 0);  // not seen in the second frame
  // A zero covariance means "not measured": skipped, and the track is broken.
  h.update({{1, I, core::Mat6::Zero(), core::Vec3(0, 0, 2)}}, I, I);
  EXPECT_EQ(h.evidence(1, core::Vec3(0, 0, 2)).frames, 0);
  EXPECT_EQ(h.evidence(99, core::Vec3(0, 0, 2)).frames, 0);
}

}  // namespace
}  // namespace tessera::system
