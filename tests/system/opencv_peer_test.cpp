// The OpenCV peers' convention: on a rendered pair with a known camera motion, the wrapper's
// T_prev_cur equals the motion (OpenCV's Rt maps source points into the destination frame; the
// wrapper passes the current frame as source).
#include <gtest/gtest.h>

#include <cmath>

#include "slam/system/opencv_odometry.h"
#include "tests/motion/rendered_pair.h"

namespace tessera::system {
namespace {

double rotationDeg(const core::SE3& T) { return T.log().tail<3>().norm() * 180.0 / M_PI; }

class OpenCvPeer : public ::testing::TestWithParam<bool> {
 protected:
  static render::Renderer& renderer() {
    static render::Renderer r;
    return r;
  }
};

TEST_P(OpenCvPeer, ReturnsTheEgocentricMotionPrevFromCur) {
  // 3 cm forward, 2 cm sideways, 1.5 deg yaw: a fast 30 Hz robot step.
  const core::SE3 motion =
      core::SE3::exp((core::Vec6() << 0.02, 0.0, 0.03, 0.0, 0.026, 0.0).finished());
  const testing::RenderedPair p = testing::renderPair(renderer(), motion);
  OpenCvOdometry odo(GetParam(), p.K);
  EXPECT_FALSE(odo.track(p.prev.bgr, p.prev.depth).has_value());  // first frame
  const std::optional<core::SE3> T = odo.track(p.cur.bgr, p.cur.depth);
  ASSERT_TRUE(T.has_value());
  const core::SE3 expected = p.T_cur_prev().inverse();  // = motion
  const core::SE3 err = expected.inverse() * *T;
  // The peer's own accuracy on this pair, not ours to tune: RgbdIcp 1.9 mm, Rgbd 4.8 mm in the
  // Release build, 5.0 mm in the ASan + UBSan build (compiled differently, it lands on the other
  // side of a 5 mm bound). 8 mm keeps the check about the convention, which would be off by
  // more than 50 mm (below).
  EXPECT_LT(err.translation().norm(), 0.008) << "translation " << T->translation().transpose();
  EXPECT_LT(rotationDeg(err), 0.2);
  // The inverse convention would be off by twice the motion.
  EXPECT_GT((T->inverse().translation() - expected.translation()).norm(), 0.05);
}

INSTANTIATE_TEST_SUITE_P(RgbdAndRgbdIcp, OpenCvPeer, ::testing::Values(false, true),
                         [](const auto& param_info) {
                           return param_info.param ? "RgbdIcp" : "Rgbd";
                         });

TEST(OpenCvPeerConversion, RtMatrixRoundTrip) {
  const core::SE3 T = core::SE3::exp((core::Vec6() << 0.1, -0.2, 0.3, 0.05, -0.02, 0.1).finished());
  cv::Mat Rt(4, 4, CV_64FC1);
  const core::Mat4 m = T.matrix();
  for (int r = 0; r < 4; ++r) {
    for (int c = 0; c < 4; ++c) Rt.at<double>(r, c) = m(r, c);
  }
  const core::SE3 back = se3FromCvRt(Rt);
  EXPECT_LT((back.matrix() - m).norm(), 1e-12);
}

}  // namespace
}  // namespace tessera::system
