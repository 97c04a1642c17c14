#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <map>
#include <opencv2/core/utility.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include "slam/core/error.h"
#include "slam/motion/feature_matching.h"
#include "slam/motion/plane_association.h"
#include "slam/motion/plane_features.h"
#include "tests/motion/rendered_pair.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;

SE3 cameraMotion(double forward, double yaw_deg) {
  // Camera frame: z forward, y down; a yaw of the robot is a rotation about camera -y.
  const Eigen::AngleAxisd yaw(yaw_deg * M_PI / 180.0, Vec3(0, -1, 0));
  return SE3(yaw.toRotationMatrix(), Vec3(0, 0, forward));
}

// GT surface id of each plane: the majority of the rendered surface ids under its mask.
std::vector<int> planeSurfaces(const segment::FrameSegmentation& s, const cv::Mat& surface) {
  std::vector<std::map<int, int>> votes(s.planes.size());
  for (int v = 0; v < surface.rows; ++v)
    for (int u = 0; u < surface.cols; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      if (s.isPlane(l)) ++votes[l][surface.at<uint16_t>(v, u)];
    }
  std::vector<int> out;
  for (const auto& m : votes) {
    int best = -1, n = -1;
    for (const auto& [id, c] : m)
      if (c > n) best = id, n = c;
    out.push_back(best);
  }
  return out;
}

class MotionFixture : public ::testing::Test {
 protected:
  static render::Renderer& renderer() {
    static render::Renderer r;
    return r;
  }
  void build(const SE3& motion, const SE3& box_motion = SE3()) {
    pair_ = testing::renderPair(renderer(), motion, box_motion);
    seg_prev_ = segment::segmentFrame(pair_.prev.bgr, pair_.prev.depth, pair_.K);
    seg_cur_ = segment::segmentFrame(pair_.cur.bgr, pair_.cur.depth, pair_.K);
    f_prev_ = extractor_.extract(pair_.prev.bgr, pair_.prev.depth, pair_.K, seg_prev_);
    f_cur_ = extractor_.extract(pair_.cur.bgr, pair_.cur.depth, pair_.K, seg_cur_);
  }
  testing::RenderedPair pair_;
  segment::FrameSegmentation seg_prev_, seg_cur_;
  FeatureExtractor extractor_;
  FrameFeatures f_prev_, f_cur_;
};

TEST_F(MotionFixture, FeaturesHaveDepthSegmentsAndCovariances) {
  build(cameraMotion(0.05, 2.0));
  ASSERT_GT(f_prev_.size(), 400u);
  ASSERT_EQ(f_prev_.descriptors.rows, static_cast<int>(f_prev_.size()));
  std::size_t on_planes = 0;
  for (std::size_t p = 0; p < f_prev_.per_plane.size(); ++p) {
    on_planes += f_prev_.per_plane[p].size();
    for (int k : f_prev_.per_plane[p]) EXPECT_EQ(f_prev_.segment[k], static_cast<int>(p));
  }
  EXPECT_GT(on_planes, f_prev_.size() * 7 / 10);  // all planes; the rest sit on their borders
  const core::DepthNoiseModel noise;
  for (std::size_t k = 0; k < f_prev_.size(); ++k) {
    const Vec3& x = f_prev_.points[k];
    ASSERT_TRUE(x.allFinite());
    EXPECT_GT(x.z(), 0.0);
    const core::Mat3& C = f_prev_.covariances[k];
    EXPECT_NEAR(std::sqrt(C(2, 2)), noise.axialSigma(x.z()), 1e-12);
    EXPECT_GT(Eigen::SelfAdjointEigenSolver<core::Mat3>(C).eigenvalues().minCoeff(), 0.0);
  }
  // Features on more than one plane: the grid spreads them.
  int planes_with_features = 0;
  for (const auto& v : f_prev_.per_plane) planes_with_features += v.size() >= 10;
  EXPECT_GE(planes_with_features, 3);
}

TEST_F(MotionFixture, MatchesAgreeWithTheTrueMotion) {
  build(cameraMotion(0.05, 2.0));
  const std::vector<KeypointMatch> m = matchFeatures(f_prev_, f_cur_);
  ASSERT_GT(m.size(), 150u);
  const SE3 T = pair_.T_cur_prev();
  int inliers = 0;
  for (const auto& k : m)
    inliers += (T * f_prev_.points[k.prev] - f_cur_.points[k.cur]).norm() < 0.06;
  EXPECT_GT(inliers, static_cast<int>(0.9 * m.size())) << inliers << " of " << m.size();
  for (std::size_t i = 1; i < m.size(); ++i) EXPECT_LT(m[i - 1].cur, m[i].cur);
}

TEST_F(MotionFixture, DeterministicAcrossThreadCounts) {
  build(cameraMotion(0.05, 2.0));
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const FrameFeatures a = extractor_.extract(pair_.prev.bgr, pair_.prev.depth, pair_.K, seg_prev_);
  cv::setNumThreads(threads);
  ASSERT_EQ(a.size(), f_prev_.size());
  EXPECT_EQ(cv::norm(a.descriptors, f_prev_.descriptors, cv::NORM_INF), 0.0);
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a.points[k], f_prev_.points[k]);
}

// The reference the one-pass extractor must reproduce: ORB detect, the grid, then ORB compute
// on the kept keypoints (a second pyramid), as FeatureExtractor did before; then the depth and
// segment filter. Returns the kept keypoints and their descriptors.
std::pair<std::vector<cv::KeyPoint>, cv::Mat> detectThenCompute(
    const FeatureOptions& o, const cv::Mat& bgr, const cv::Mat& depth,
    const segment::FrameSegmentation& seg) {
  auto make = [&](int threshold) {
    return cv::ORB::create(2 * o.max_features, static_cast<float>(o.scale_factor), o.levels, 31, 0,
                           2, cv::ORB::HARRIS_SCORE, 31, threshold);
  };
  const cv::Ptr<cv::ORB> orb = make(o.fast_threshold);
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  const cv::Mat mask = seg.segment_labels >= 0;
  std::vector<cv::KeyPoint> kps;
  orb->detect(gray, kps, mask);
  if (static_cast<int>(kps.size()) < o.max_features / 2)
    make(o.fast_threshold_min)->detect(gray, kps, mask);
  kps = distributeKeypoints(kps, o.max_features, gray.cols, gray.rows, o.grid_cols, o.grid_rows);
  cv::Mat desc;
  orb->compute(gray, kps, desc);
  std::vector<cv::KeyPoint> out;
  cv::Mat out_desc;
  for (std::size_t i = 0; i < kps.size(); ++i) {
    const int u = static_cast<int>(std::lround(kps[i].pt.x)),
              v = static_cast<int>(std::lround(kps[i].pt.y));
    if (!(depth.at<float>(v, u) > 0.f) || seg.segment_labels.at<int>(v, u) < 0) continue;
    out.push_back(kps[i]);
    out_desc.push_back(desc.row(static_cast<int>(i)));
  }
  return {out, out_desc};
}

void expectSameFeatures(const FrameFeatures& f, const std::vector<cv::KeyPoint>& kps,
                        const cv::Mat& desc) {
  ASSERT_EQ(f.size(), kps.size());
  for (std::size_t k = 0; k < kps.size(); ++k) {
    EXPECT_EQ(f.keypoints[k].pt, kps[k].pt) << k;
    EXPECT_EQ(f.keypoints[k].octave, kps[k].octave) << k;
    EXPECT_EQ(f.keypoints[k].angle, kps[k].angle) << k;
    EXPECT_EQ(f.keypoints[k].response, kps[k].response) << k;
  }
  ASSERT_EQ(f.descriptors.size(), desc.size());
  EXPECT_EQ(cv::norm(f.descriptors, desc, cv::NORM_HAMMING), 0.0);
}

// One ORB pass (detectAndCompute, then the grid picks descriptor rows) gives the keypoints,
// order and descriptor bits of detect + grid + compute, with and without the low-threshold
// retry (a FAST threshold of 120 finds fewer than half the wanted corners and forces it). The
// reference masks ORB by the segmentation (labels >= 0), the extractor by valid depth.
TEST_F(MotionFixture, OnePassFeaturesEqualDetectThenCompute) {
  build(cameraMotion(0.05, 2.0));
  for (const int threshold : {20, 120}) {
    FeatureOptions o;
    o.fast_threshold = threshold;
    const FeatureExtractor extractor(o);
    const FrameFeatures f = extractor.extract(pair_.prev.bgr, pair_.prev.depth, pair_.K, seg_prev_);
    const auto [kps, desc] = detectThenCompute(o, pair_.prev.bgr, pair_.prev.depth, seg_prev_);
    ASSERT_GT(kps.size(), 300u) << threshold;
    SCOPED_TRACE(threshold);
    expectSameFeatures(f, kps, desc);
  }
}

// A caller that already has the grey image (System shares it with the frame pyramid) gets the
// same features as from the colour image.
TEST_F(MotionFixture, GreyInputGivesTheSameFeatures) {
  build(cameraMotion(0.05, 2.0));
  cv::Mat gray;
  cv::cvtColor(pair_.prev.bgr, gray, cv::COLOR_BGR2GRAY);
  const FrameFeatures g = extractor_.extract(gray, pair_.prev.depth, pair_.K, seg_prev_);
  ASSERT_EQ(g.size(), f_prev_.size());
  expectSameFeatures(g, f_prev_.keypoints, f_prev_.descriptors);
  for (std::size_t k = 0; k < g.size(); ++k) {
    EXPECT_EQ(g.points[k], f_prev_.points[k]);
    EXPECT_EQ(g.segment[k], f_prev_.segment[k]);
  }
}

// The plane depth gate drops exactly the plane keypoints whose depth sample is off their plane:
// depth biased by 20 cm on the left half (as a depth edge or unregistered depth would be) loses
// those keypoints, the right half keeps the same keypoints and points as without the gate.
TEST_F(MotionFixture, PlaneDepthGateDropsKeypointsOffTheirPlane) {
  build(cameraMotion(0.05, 2.0));
  cv::Mat depth = pair_.prev.depth.clone();
  const int half = depth.cols / 2;
  depth(cv::Rect(0, 0, half, depth.rows)) += 0.2;
  const FrameFeatures plain = extractor_.extract(pair_.prev.bgr, depth, pair_.K, seg_prev_);
  FeatureOptions o;
  o.plane_depth_gate = 3.0;
  const FrameFeatures gated =
      FeatureExtractor(o).extract(pair_.prev.bgr, depth, pair_.K, seg_prev_);
  std::size_t left_on_planes = 0, right = 0;
  std::vector<std::pair<float, float>> kept;
  for (std::size_t k = 0; k < gated.size(); ++k) {
    const bool on_plane = seg_prev_.isPlane(gated.segment[k]);
    if (gated.keypoints[k].pt.x < half - 1 && on_plane) ++left_on_planes;
    kept.push_back({gated.keypoints[k].pt.x, gated.keypoints[k].pt.y});
  }
  EXPECT_EQ(left_on_planes, 0u);
  for (std::size_t k = 0; k < plain.size(); ++k) {
    if (plain.keypoints[k].pt.x <= half + 1) continue;
    ++right;
    const std::pair<float, float> p{plain.keypoints[k].pt.x, plain.keypoints[k].pt.y};
    EXPECT_NE(std::find(kept.begin(), kept.end(), p), kept.end()) << p.first << " " << p.second;
  }
  EXPECT_GT(right, 100u);
  EXPECT_LT(gated.size(), plain.size());
  o.plane_depth_gate = -1.0;
  EXPECT_THROW(FeatureExtractor{o}, core::ParameterError);
}

TEST_F(MotionFixture, PlaneDepthFusionPullsKeypointsOntoTheirPlane) {
  build(cameraMotion(0.05, 2.0));
  // The depth-noise model's axial noise on the rendered depth, and the left half pushed 0.2 m
  // back (off its planes, as a corner in front of a plane would be).
  cv::Mat depth = pair_.prev.depth.clone();
  const core::DepthNoiseModel noise;
  cv::RNG rng(42);
  for (int v = 0; v < depth.rows; ++v) {
    for (int u = 0; u < depth.cols; ++u) {
      float& z = depth.at<float>(v, u);
      if (z > 0.f) z += static_cast<float>(rng.gaussian(noise.axialSigma(z)));
      if (z > 0.f && u < depth.cols / 2) z += 0.2f;
    }
  }
  FeatureOptions o;
  o.plane_depth_sigma = 0.002;
  const FrameFeatures plain = extractor_.extract(pair_.prev.bgr, depth, pair_.K, seg_prev_);
  const FrameFeatures fused =
      FeatureExtractor(o).extract(pair_.prev.bgr, depth, pair_.K, seg_prev_);
  ASSERT_EQ(plain.size(), fused.size());  // fusion moves keypoints, it drops none
  double dist_plain = 0, dist_fused = 0, var_plain = 0, var_fused = 0;
  int right = 0, left_same = 0, left = 0;
  for (std::size_t k = 0; k < plain.size(); ++k) {
    ASSERT_EQ(plain.keypoints[k].pt, fused.keypoints[k].pt);
    const int s = plain.segment[k];
    if (!seg_prev_.isPlane(s)) {
      EXPECT_EQ(plain.points[k], fused.points[k]);  // super-pixel keypoints are untouched
      continue;
    }
    const segment::Plane& pl = seg_prev_.planes[static_cast<std::size_t>(s)];
    if (plain.keypoints[k].pt.x < depth.cols / 2 - 1) {
      ++left;
      left_same += plain.points[k] == fused.points[k];  // 0.2 m off: keeps its own depth
      continue;
    }
    if (plain.keypoints[k].pt.x <= depth.cols / 2 + 1) continue;
    ++right;
    dist_plain += std::abs(pl.normal.dot(plain.points[k]) + pl.d);
    dist_fused += std::abs(pl.normal.dot(fused.points[k]) + pl.d);
    var_plain += pl.normal.dot(plain.covariances[k] * pl.normal);
    var_fused += pl.normal.dot(fused.covariances[k] * pl.normal);
    const Eigen::SelfAdjointEigenSolver<core::Mat3> es(fused.covariances[k]);
    EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  }
  ASSERT_GT(right, 100);
  ASSERT_GT(left, 50);
  EXPECT_EQ(left_same, left);
  EXPECT_LT(dist_fused, 0.5 * dist_plain) << dist_fused / right << " vs " << dist_plain / right;
  EXPECT_LT(var_fused, 0.5 * var_plain);
  o.plane_depth_sigma = -1.0;
  EXPECT_THROW(FeatureExtractor{o}, core::ParameterError);
}

TEST_F(MotionFixture, PlaneAssociationFollowsSurfaces) {
  for (const bool with_prior : {false, true}) {
    // 30 Hz at 0.6 m/s and 30 deg/s: a brisk robot.
    build(cameraMotion(0.02, 1.0));
    const std::vector<int> gt_prev = planeSurfaces(seg_prev_, pair_.prev.surface);
    const std::vector<int> gt_cur = planeSurfaces(seg_cur_, pair_.cur.surface);
    const PlaneAssociation a = with_prior ? associatePlanes(seg_prev_, seg_cur_, pair_.K, {},
                                                            pair_.T_cur_prev(), pair_.prev.depth)
                                          : associatePlanes(seg_prev_, seg_cur_, pair_.K);
    int matched = 0, possible = 0;
    for (std::size_t c = 0; c < gt_cur.size(); ++c) {
      const bool exists = std::count(gt_prev.begin(), gt_prev.end(), gt_cur[c]) >= 1;
      possible += exists;
      if (a.prev_of_cur[c] >= 0) {
        ++matched;
        EXPECT_EQ(gt_prev[a.prev_of_cur[c]], gt_cur[c]) << "plane " << c << " prior " << with_prior;
        EXPECT_GT(a.jaccard[c], 0.5);
      }
    }
    // Four surfaces in view, one plane each: the surface a box cuts in two is one plane since
    // the occluded-pieces join (SegmentOptions::join_occluded_planes; five planes without).
    EXPECT_GE(possible, 4);
    EXPECT_EQ(matched, possible) << "prior " << with_prior;
  }
}

TEST_F(MotionFixture, MovingBoxPlanesStillAssociate) {
  build(SE3(), SE3(core::Mat3::Identity(), Vec3(0.0, 0.05, 0.0)));
  const std::vector<int> gt_prev = planeSurfaces(seg_prev_, pair_.prev.surface);
  const std::vector<int> gt_cur = planeSurfaces(seg_cur_, pair_.cur.surface);
  const PlaneAssociation a = associatePlanes(seg_prev_, seg_cur_, pair_.K);
  int box_matches = 0;
  for (std::size_t c = 0; c < gt_cur.size(); ++c) {
    if (a.prev_of_cur[c] < 0) continue;
    EXPECT_EQ(gt_prev[a.prev_of_cur[c]], gt_cur[c]);
    box_matches += gt_cur[c] >= 11;
  }
  EXPECT_GE(box_matches, 1);
}

TEST(PlaneAssociation, TransformPlaneKeepsPointsOnIt) {
  segment::Plane p;
  p.normal = Vec3(0.2, -0.3, -1).normalized();
  p.centroid = Vec3(0.1, 0.2, 2.0);
  p.d = -p.normal.dot(p.centroid);
  const SE3 T = SE3::exp((core::Vec6() << 0.1, -0.2, 0.3, 0.05, 0.1, -0.2).finished());
  const segment::Plane q = transformPlane(p, T);
  const Vec3 x = p.centroid + Vec3(0.3, 0.1, 0).cross(p.normal);
  EXPECT_NEAR(p.signedDistance(x), 0.0, 1e-12);
  EXPECT_NEAR(q.signedDistance(T * x), 0.0, 1e-12);
  EXPECT_NEAR(q.normal.norm(), 1.0, 1e-12);
}

TEST(PlaneIdTracker, KeepsIdsOfMatchedPlanes) {
  PlaneIdTracker t;
  EXPECT_EQ(t.update(nullptr, 3), (std::vector<int>{0, 1, 2}));
  PlaneAssociation a;
  a.prev_of_cur = {2, -1, 0, 1};
  EXPECT_EQ(t.update(&a, 4), (std::vector<int>{2, 3, 0, 1}));
  a.prev_of_cur = {-1, 3};
  EXPECT_EQ(t.update(&a, 2), (std::vector<int>{4, 1}));
}

TEST(DistributeKeypoints, RespectsCellQuotaAndIsOrderIndependent) {
  std::vector<cv::KeyPoint> kps;
  for (int i = 0; i < 100; ++i)
    kps.emplace_back(cv::Point2f(1.0f + i * 0.01f, 1.0f), 7.f, -1, 100.f - i);
  for (int i = 0; i < 10; ++i) kps.emplace_back(cv::Point2f(630.f, 470.f - i), 7.f, -1, 1.f);
  std::vector<cv::KeyPoint> shuffled(kps.rbegin(), kps.rend());
  const auto a = distributeKeypoints(kps, 20, 640, 480, 2, 2);
  const auto b = distributeKeypoints(shuffled, 20, 640, 480, 2, 2);
  ASSERT_EQ(a.size(), 20u);
  int far_corner = 0;
  for (const auto& k : a) far_corner += k.pt.x > 320;
  EXPECT_EQ(far_corner, 5);  // quota ceil(20 / 4), though all weaker than the first cell's
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].pt, b[i].pt);
}

}  // namespace
}  // namespace tessera::motion
