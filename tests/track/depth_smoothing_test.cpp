#include "slam/track/depth_smoothing.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "slam/track/joint_tracker.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

constexpr double kAbs = 0.02, kRel = 0.03;  // TrackOptions' merge tolerance

cv::Mat plane(int w, int h, double z0, double gu, double gv) {
  cv::Mat z(h, w, CV_32FC1);
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) z.at<float>(v, u) = static_cast<float>(z0 + gu * u + gv * v);
  }
  return z;
}

// Kinect-like disparity quantisation: 1/8 px steps of f b / z (f 262.5 px at QVGA, b 7.5 cm).
float quantise(float z) {
  const double fb = 262.5 * 0.075;
  return static_cast<float>(fb / (std::round(fb / z * 8.0) / 8.0));
}

TEST(DepthSmoothing, APlaneIsKeptExactlyAtAnySlopeAndUpToTheBorder) {
  // The floor seen at a grazing angle: 2 cm per pixel in v; a pair mean is exact on any plane.
  const cv::Mat z = plane(64, 48, 1.5, 0.004, 0.02);
  const cv::Mat s = smoothDepthPairs(z, 3, kAbs, kRel);
  double worst = 0;
  for (int v = 0; v < z.rows; ++v) {
    for (int u = 0; u < z.cols; ++u) {
      worst = std::max(worst, std::abs(double(s.at<float>(v, u)) - z.at<float>(v, u)));
    }
  }
  EXPECT_LT(worst, 2e-6);
}

TEST(DepthSmoothing, AQuantisedSlopeComesBackCloseToTheTruePlane) {
  const cv::Mat truth = plane(80, 60, 2.0, 0.002, 0.003);
  cv::Mat q = truth.clone();
  for (auto it = q.begin<float>(); it != q.end<float>(); ++it) *it = quantise(*it);
  auto rms = [&](const cv::Mat& m) {
    double s = 0;
    int n = 0;
    for (int v = 8; v < 52; ++v) {
      for (int u = 8; u < 72; ++u, ++n) s += std::pow(m.at<float>(v, u) - truth.at<float>(v, u), 2);
    }
    return std::sqrt(s / n);
  };
  const double before = rms(q), after = rms(smoothDepthPairs(q, 3, kAbs, kRel));
  EXPECT_GT(before, 0.003);  // steps of ~1.3 cm at 2 m
  EXPECT_LT(after, 0.35 * before) << before << " -> " << after;
}

TEST(DepthSmoothing, OcclusionEdgesAndHolesAreNeverAveragedIn) {
  cv::Mat z(40, 40, CV_32FC1, cv::Scalar(2.0f));
  z.colRange(20, 40).setTo(1.2f);  // a box edge 0.8 m in front of the wall
  z.at<float>(10, 5) = 0.0f;       // a hole
  z.at<float>(30, 30) = 0.0f;
  const cv::Mat s = smoothDepthPairs(z, 3, kAbs, kRel);
  for (int v = 0; v < 40; ++v) {
    for (int u = 0; u < 40; ++u) {
      const float want = (u == 5 && v == 10) || (u == 30 && v == 30) ? 0.0f : u < 20 ? 2.0f : 1.2f;
      ASSERT_NEAR(s.at<float>(v, u), want, 1e-6) << u << "," << v;
    }
  }
  // A lone valid pixel among holes keeps its value.
  cv::Mat lone(9, 9, CV_32FC1, cv::Scalar(0.0f));
  lone.at<float>(4, 4) = 1.7f;
  EXPECT_EQ(smoothDepthPairs(lone, 3, kAbs, kRel).at<float>(4, 4), 1.7f);
}

TEST(DepthSmoothing, SameBitsForAnyThreadCountAndBadInputThrows) {
  cv::Mat q = plane(320, 240, 1.0, 0.01, 0.004);
  cv::RNG rng(7);
  for (auto it = q.begin<float>(); it != q.end<float>(); ++it) {
    *it = quantise(*it + static_cast<float>(rng.gaussian(0.004)));
  }
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const cv::Mat a = smoothDepthPairs(q, 3, kAbs, kRel);
  cv::setNumThreads(2);
  const cv::Mat b = smoothDepthPairs(q, 3, kAbs, kRel);
  cv::setNumThreads(threads);
  EXPECT_EQ(cv::norm(a, b, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(smoothDepthPairs(q, 0, kAbs, kRel), q, cv::NORM_INF), 0.0);
  EXPECT_THROW(smoothDepthPairs(cv::Mat(4, 4, CV_16UC1), 3, kAbs, kRel), core::ParameterError);
  EXPECT_THROW(smoothDepthPairs(q, -1, kAbs, kRel), core::ParameterError);
  TrackOptions o;
  o.depth_smooth_radius = -1;
  EXPECT_THROW(o.validate(), core::ParameterError);
}

// The definition, pixel by pixel: the centre plus every symmetric pair (p + d, p - d) of the
// window, both inside the image with depth and whose mean is within the tolerance of the centre,
// added in the window's order (rows below, then the right half of the centre row). The
// vectorised pass must give exactly these bits.
cv::Mat smoothDepthPairsByPixel(const cv::Mat& z, int r, float ta, float tr) {
  cv::Mat out = z.clone();
  auto at = [&](int v, int u) {
    return v >= 0 && v < z.rows && u >= 0 && u < z.cols ? z.at<float>(v, u) : 0.0f;
  };
  for (int v = 0; v < z.rows; ++v) {
    for (int u = 0; u < z.cols; ++u) {
      const float c = z.at<float>(v, u);
      if (c <= 0.0f) continue;
      float sum = c, n = 1.0f;
      for (int dv = 0; dv <= r; ++dv) {
        for (int du = dv == 0 ? 1 : -r; du <= r; ++du) {
          const float a = at(v + dv, u + du), b = at(v - dv, u - du);
          if (a > 0.0f && b > 0.0f && std::abs(a + b - 2.0f * c) <= ta + tr * c) {
            sum += a + b;
            n += 2.0f;
          }
        }
      }
      out.at<float>(v, u) = sum / n;
    }
  }
  return out;
}

TEST(DepthSmoothing, EqualsItsPixelByPixelDefinitionBitForBit) {
  // Quantised noisy depth with holes and a step (pairs across it are refused), on sizes that
  // are no multiple of a vector width, for several radii.
  for (const cv::Size size : {cv::Size(37, 23), cv::Size(64, 48), cv::Size(101, 7)}) {
    cv::Mat q = plane(size.width, size.height, 1.2, 0.01, 0.004);
    cv::RNG rng(11);
    for (int v = 0; v < q.rows; ++v) {
      for (int u = 0; u < q.cols; ++u) {
        float& d = q.at<float>(v, u);
        if (u > size.width / 2) d += 0.3f;
        d = quantise(d + static_cast<float>(rng.gaussian(0.004)));
        if (rng.uniform(0.0, 1.0) < 0.1) d = 0.0f;
      }
    }
    for (int r = 1; r <= 4; ++r) {
      const cv::Mat fast = smoothDepthPairs(q, r, kAbs, kRel);
      const cv::Mat ref =
          smoothDepthPairsByPixel(q, r, static_cast<float>(kAbs), static_cast<float>(kRel));
      EXPECT_EQ(cv::norm(fast != ref, cv::NORM_L1), 0.0) << size << " r " << r;
    }
  }
}

// What the smoothing is for: on disparity-quantised depth the finest level's own optimum
// underestimates a forward motion. The rendered two-box room, the camera 1.2 cm forward, both
// depth images quantised; dense-static solved to convergence at the finest level.
TEST(DepthSmoothing, TheConvergedForwardMotionOnQuantisedDepthIsNotShortened) {
  testing::MultibodyScene scene = testing::twoBoxScene();
  scene.camera_cur =
      scene.camera_prev *
      core::SE3::exp((core::Vec6() << 0.001, 0.0, 0.012, 0.0, 0.002, 0.0).finished());
  testing::MultibodyPair pair = testing::renderMultibody(testing::sharedRenderer(), scene);
  for (cv::Mat* d : {&pair.prev.depth, &pair.cur.depth}) {
    for (auto it = d->begin<float>(); it != d->end<float>(); ++it) {
      if (*it > 0.0f) *it = quantise(*it);
    }
  }
  const core::SE3 truth = pair.cameraMotion();
  auto forwardError = [&](int radius) {
    TrackOptions o;
    o.estimate_gamma = false;
    o.depth_smooth_radius = radius;
    o.finest_max_irls_iterations = 12;
    o.convergence_translation = 1e-7;
    o.convergence_rotation = 1e-9;
    const FramePyramid prev = FramePyramid::build(pair.prev.bgr, pair.prev.depth, pair.K, o);
    const FramePyramid cur = FramePyramid::build(pair.cur.bgr, pair.cur.depth, pair.K, o);
    TrackInput in;
    in.prev = &prev;
    in.cur = &cur;
    const TrackResult r = JointTracker(o).track(in);
    EXPECT_TRUE(r.valid) << r.message;
    return r.T_prev_cur.translation().z() - truth.translation().z();
  };
  const double raw = forwardError(0), smoothed = forwardError(3);
  std::printf("forward error raw %.3f mm, smoothed %.3f mm (of %.1f mm)\n", 1e3 * raw,
              1e3 * smoothed, 1e3 * truth.translation().z());
  // Raw: -11.1 of 12.0 mm (the terraces hold the solve near zero); smoothed: -0.37 mm.
  EXPECT_LT(raw, -0.006);
  EXPECT_LT(std::abs(smoothed), 0.001);
}

}  // namespace
}  // namespace tessera::track
