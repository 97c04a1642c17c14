// Multimotion on real Kinect v1 frames (Microsoft 7-Scenes kitchen, 1000 frames, static scene):
// every plane moves with the camera, so the bodies must agree with the ground-truth camera
// motion and most of the planar area must form one body. Skips when the shared data is absent.
#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "slam/motion/feature_matching.h"
#include "slam/motion/multimotion.h"
#include "tests/testing/test_data.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;

struct RealFrame {
  cv::Mat bgr, depth;
  SE3 T_world_camera;
};

// Ground truth of 7-Scenes in the TUM layout: one "t tx ty tz qx qy qz qw" line per frame, in
// frame order, file names rgb/<t>.jpg and depth/<t>.png (millimetres).
std::vector<std::pair<std::string, SE3>> readGroundTruth(const std::string& folder) {
  std::ifstream in(folder + "/groundtruth.txt");
  std::vector<std::pair<std::string, SE3>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string stamp;
    double tx, ty, tz, qx, qy, qz, qw;
    s >> stamp >> tx >> ty >> tz >> qx >> qy >> qz >> qw;
    out.emplace_back(stamp, SE3(Eigen::Quaterniond(qw, qx, qy, qz), Vec3(tx, ty, tz)));
  }
  return out;
}

RealFrame loadFrame(const std::string& folder, const std::pair<std::string, SE3>& gt) {
  RealFrame f;
  f.bgr = cv::imread(folder + "/rgb/" + gt.first + ".jpg", cv::IMREAD_COLOR);
  const cv::Mat raw = cv::imread(folder + "/depth/" + gt.first + ".png", cv::IMREAD_UNCHANGED);
  raw.convertTo(f.depth, CV_32F, 1.0 / 1000.0);
  f.depth.setTo(0.0f, raw == 65535);
  f.T_world_camera = gt.second;
  return f;
}

// Every 50th frame pair of the static kitchen. A static scene has one true motion, so (1) the
// E_p edges should merge (b > 0.9) and (2) the bodies' priors should be the camera motion (the
// one with the most inliers is checked; single small planes are far less precise). Planes that
// E_p does not connect (the kitchen's planes are often separated by depth gaps or the shadows
// of the unregistered depth) are bodies of their own, so the number of bodies says little.
// Printed, not asserted: how many reliable bodies' errors are within their covariance, and the
// noise model's calibration (whitened squared residuals at the true motion should be
// chi-square with 3 dof, median 2.37). Measured numbers are in docs/motion.md.
TEST(MultimotionReal, SevenScenesKitchenStaticSceneMovesWithTheCamera) {
  TESSERA_REQUIRE_DATA(folder, "7scenes-kitchen-1000");
  const auto gt = readGroundTruth(folder);
  ASSERT_GE(gt.size(), 1000u);
  core::Intrinsics K;
  K.fx = K.fy = 585.0;
  K.cx = 320.0;
  K.cy = 240.0;
  const FeatureExtractor extractor;
  int edges = 0, merged = 0, reliable = 0, consistent = 0;
  std::vector<double> err_t, err_r, chi2_median, ms;
  for (std::size_t k = 0; k + 1 < gt.size(); k += 50) {
    const RealFrame a = loadFrame(folder, gt[k]), b = loadFrame(folder, gt[k + 1]);
    ASSERT_FALSE(a.bgr.empty() || b.bgr.empty() || a.depth.empty() || b.depth.empty());
    const segment::FrameSegmentation sa = segment::segmentFrame(a.bgr, a.depth, K);
    const segment::FrameSegmentation sb = segment::segmentFrame(b.bgr, b.depth, K);
    const FrameFeatures fa = extractor.extract(a.bgr, a.depth, K, sa);
    const FrameFeatures fb = extractor.extract(b.bgr, b.depth, K, sb);
    const std::vector<KeypointMatch> m = matchFeatures(fa, fb);
    const PlaneAssociation assoc = associatePlanes(sa, sb, K);
    const MultimotionResult r = segmentMultimotion(sa, sb, fa, fb, m, assoc);
    const SE3 truth = a.T_world_camera.inverse() * b.T_world_camera;
    ms.push_back(r.timings.total_ms);
    for (const PlaneEdgeScore& e : r.edges) {
      ++edges;
      merged += e.score > 0.9;
    }
    const RigidBody* best = nullptr;
    for (const RigidBody& body : r.bodies) {
      if (!body.prior.reliable) continue;
      const core::Vec6 e = (truth * body.prior.T.inverse()).log();
      ++reliable;
      consistent += e.dot(body.prior.covariance.inverse() * e) < 22.5;
      if (!best || body.prior.inliers > best->prior.inliers) best = &body;
    }
    if (best) {
      err_t.push_back((best->prior.T.translation() - truth.translation()).norm());
      err_r.push_back(core::logSO3(best->prior.T.rotation().transpose() * truth.rotation()).norm() *
                      180.0 / M_PI);
    }
    std::vector<double> s2;
    for (const PlaneObservation& o : buildPlaneObservations(sa, sb, fa, fb, m, assoc, {})) {
      for (const KeypointPair& p : o.pairs) {
        s2.push_back((p.whitening * (p.prev - truth * p.cur)).squaredNorm());
      }
    }
    if (!s2.empty()) {
      std::nth_element(s2.begin(), s2.begin() + s2.size() / 2, s2.end());
      chi2_median.push_back(s2[s2.size() / 2]);
    }
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() / 2];
  };
  auto quantile90 = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v.empty() ? 0.0 : v[v.size() * 9 / 10];
  };
  std::printf(
      "7-Scenes kitchen, %zu pairs: %d of %d E_p edges merged; %d of %d reliable bodies within "
      "their covariance (chi2 6 dof < 22.5); body with most inliers: error median %.1f mm / %.2f "
      "deg, 90 %% %.1f mm / %.2f deg; whitened chi2 at the true motion: median of medians %.2f "
      "(model: 2.37); multimotion %.2f ms median\n",
      ms.size(), merged, edges, consistent, reliable, 1000 * median(err_t), median(err_r),
      1000 * quantile90(err_t), quantile90(err_r), median(chi2_median), median(ms));
  ASSERT_GT(edges, 0);
  EXPECT_GE(merged, 0.75 * edges);
  EXPECT_LT(median(err_t), 0.01);
  EXPECT_LT(median(err_r), 0.5);
}

}  // namespace
}  // namespace tessera::motion
