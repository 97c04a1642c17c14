#include "slam/render/projection.h"

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/render/look_at.h"

namespace tessera::render {
namespace {

// GL window coordinates of a camera-frame point under projectionMatrix and a full viewport.
Eigen::Vector3d toWindow(const Eigen::Matrix4d& P, const core::Vec3& p, int w, int h) {
  const Eigen::Vector4d clip = P * p.homogeneous();
  const Eigen::Vector3d ndc = clip.head<3>() / clip.w();
  return Eigen::Vector3d((ndc.x() + 1) * w / 2, (ndc.y() + 1) * h / 2, ndc.z());
}

TEST(ProjectionMatrix, WindowCoordinatesAreIntrinsicsPixelsPlusHalf) {
  core::Intrinsics K{612.5, 431.25, 203.7, 121.9, 400, 300};  // off-centre, fx != fy
  const Eigen::Matrix4d P = projectionMatrix(K, 0.1, 20.0);
  for (double z : {0.3, 1.0, 4.7, 15.0}) {
    for (double x : {-1.3, -0.2, 0.0, 0.45}) {
      for (double y : {-0.7, 0.0, 0.31}) {
        const core::Vec3 p(x * z, y * z, z);
        const Eigen::Vector2d uv = K.project(p);
        const Eigen::Vector3d win = toWindow(P, p, K.width, K.height);
        // +0.5: GL pixel centres sit at half-integers; same direction for y (no flip, row 0 of
        // the read-back image is image row 0).
        EXPECT_NEAR(win.x(), uv.x() + 0.5, 1e-9);
        EXPECT_NEAR(win.y(), uv.y() + 0.5, 1e-9);
      }
    }
  }
}

TEST(ProjectionMatrix, NearAndFarMapToTheDepthRangeEnds) {
  const core::Intrinsics K;
  const Eigen::Matrix4d P = projectionMatrix(K, 0.25, 12.0);
  EXPECT_NEAR(toWindow(P, core::Vec3(0.1, 0.2, 0.25), K.width, K.height).z(), -1.0, 1e-12);
  EXPECT_NEAR(toWindow(P, core::Vec3(-3, 1, 12.0), K.width, K.height).z(), 1.0, 1e-12);
  // Clip w is the camera z itself, so perspective division is by the metric depth.
  const Eigen::Vector4d clip = P * Eigen::Vector4d(0.3, -0.2, 3.5, 1.0);
  EXPECT_DOUBLE_EQ(clip.w(), 3.5);
}

TEST(LookAt, BuildsAComputerVisionCameraFrame) {
  const core::Vec3 eye(1, 2, 3), target(4, 2, 3);
  const core::SE3 T = lookAt(eye, target, core::Vec3::UnitZ());
  EXPECT_TRUE(T.isValid(1e-12));
  EXPECT_TRUE(T.translation().isApprox(eye));
  // z forward, y down (against world up), x right (world -y when looking along +x with z up).
  EXPECT_TRUE(T.rotation().col(2).isApprox(core::Vec3::UnitX()));
  EXPECT_TRUE(T.rotation().col(1).isApprox(-core::Vec3::UnitZ()));
  EXPECT_TRUE(T.rotation().col(0).isApprox(-core::Vec3::UnitY()));
  // The target projects onto the optical axis.
  const core::Vec3 target_cam = T.inverse() * target;
  EXPECT_NEAR(target_cam.x(), 0.0, 1e-12);
  EXPECT_NEAR(target_cam.y(), 0.0, 1e-12);
  EXPECT_NEAR(target_cam.z(), 3.0, 1e-12);
}

TEST(LookAt, RejectsDegenerateInput) {
  EXPECT_THROW(lookAt(core::Vec3::Zero(), core::Vec3::Zero(), core::Vec3::UnitZ()),
               core::ParameterError);
  EXPECT_THROW(lookAt(core::Vec3::Zero(), core::Vec3(0, 0, 2), core::Vec3::UnitZ()),
               core::ParameterError);
}

}  // namespace
}  // namespace tessera::render
