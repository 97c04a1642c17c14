#include "slam/map/surfel_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <opencv2/core/utility.hpp>
#include <vector>

#include "slam/core/error.h"
#include "slam/map/model_agreement.h"
#include "slam/map/model_alignment.h"
#include "slam/track/dense_residuals.h"
#include "tests/motion/multibody_scene.h"
#include "tests/testing/test_data.h"
#include "tests/track/track_scene.h"

namespace tessera::map {
namespace {

using core::SE3;
using core::Vec6;
using testing::rotationErrorDeg;
using testing::translationError;

// The right half of an image (the segment agreement tests' segment 1), and segment labels 0 on
// the left half, 1 on it.
cv::Rect rightHalf(cv::Size size) {
  return cv::Rect(size.width / 2, 0, size.width - size.width / 2, size.height);
}
cv::Mat halfLabels(cv::Size size) {
  cv::Mat labels(size, CV_32SC1, cv::Scalar(0));
  labels(rightHalf(size)).setTo(1);
  return labels;
}

// A scene seen from a camera path: frame k at camera_prev exp(k step).
struct Views {
  std::vector<track::FramePyramid> pyramids;
  std::vector<SE3> poses;
};

Views renderViews(testing::MultibodyScene s, int frames) {
  Views out;
  const SE3 start = s.camera_prev;
  const Vec6 step = (Vec6() << 0.012, -0.006, 0.008, 0.004, 0.009, -0.003).finished();
  track::TrackOptions o;
  for (int k = 0; k < frames; ++k) {
    s.camera_prev = s.camera_cur = start * SE3::exp(step * k);
    const testing::MultibodyPair p = testing::renderMultibody(testing::sharedRenderer(), s);
    out.pyramids.push_back(track::FramePyramid::build(p.prev.bgr, p.prev.depth, p.K, o));
    out.poses.push_back(p.prev.T_world_camera);
  }
  return out;
}

// The two-box room at rest.
const Views& views() {
  static const Views v = renderViews(testing::twoBoxScene(), 6);
  return v;
}

cv::Mat ones(const track::PyramidLevel& L) {
  return cv::Mat(L.depth.size(), CV_32FC1, cv::Scalar(1.0f));
}

// Stable after about 4 observations near the centre (the default asks for ~9; five views are
// what the tests render).
MapOptions testOptions() {
  MapOptions o;
  o.stable_confidence = 3.0;
  return o;
}

SurfelMap fusedMap(int frames = 5, const MapOptions& o = testOptions()) {
  SurfelMap m(o);
  for (int k = 0; k < frames; ++k) {
    const track::PyramidLevel& L = views().pyramids[static_cast<size_t>(k)].level(0);
    m.fuse(L, views().poses[static_cast<size_t>(k)], ones(L), k);
  }
  return m;
}

// Every static pixel of `cur` aligned to `model`, from `initial`.
RefinementInput refinementInput(const track::PyramidLevel& model, const track::PyramidLevel& cur,
                                const SE3& initial) {
  RefinementInput in;
  in.model = &model;
  in.cur = &cur;
  in.static_labels = cv::Mat(cur.depth.size(), CV_32SC1, cv::Scalar(0));
  in.initial = initial;
  return in;
}

TEST(SurfelMap, APredictionReproducesTheFramesItWasFusedFrom) {
  const SurfelMap m = fusedMap();
  ASSERT_GT(m.stableCount(), 10000);
  const track::PyramidLevel& L = views().pyramids[2].level(0);
  const Prediction p = m.render(views().poses[2], L.K);
  // Over the pixels both have: depth within a few mm (noise-free renders: only the surfels'
  // disc approximation and averaging of three views), intensity within a few grey levels.
  int both = 0, frame_valid = 0, centre_valid = 0, centre_both = 0, depth_close = 0;
  std::vector<float> grey_diff, depth_diff;
  for (int v = 0; v < L.depth.rows; ++v) {
    for (int u = 0; u < L.depth.cols; ++u) {
      const float z = L.depth.at<float>(v, u), zp = p.depth.at<float>(v, u);
      const bool centre =
          std::abs(u - L.K.cx) < L.depth.cols / 4.0 && std::abs(v - L.K.cy) < L.depth.rows / 4.0;
      if (z > 0) ++frame_valid;
      if (z > 0 && centre) ++centre_valid;
      if (!(z > 0 && zp > 0)) continue;
      ++both;
      if (centre) ++centre_both;
      if (std::abs(zp - z) < 0.005f + 0.002f * z) ++depth_close;
      depth_diff.push_back(zp - z);
      grey_diff.push_back(std::abs(p.grey.at<float>(v, u) - L.grey.at<float>(v, u)));
    }
  }
  auto median = [](std::vector<float> x) {
    std::nth_element(x.begin(), x.begin() + x.size() / 2, x.end());
    return x[x.size() / 2];
  };
  // The centre is seen in every frame (stable); the borders only in some, with low weights.
  EXPECT_GT(centre_both, 0.85 * centre_valid);
  EXPECT_GT(both, 0.5 * frame_valid);
  EXPECT_GT(depth_close, 0.95 * both);
  EXPECT_LT(std::abs(median(depth_diff)), 0.0005);
  EXPECT_LT(median(grey_diff), 0.02);
}

TEST(SurfelMap, RefinementAgainstThePredictionRecoversTheTrueMotion) {
  const SurfelMap m = fusedMap();
  const track::PyramidLevel& cur = views().pyramids[5].level(0);
  const SE3 ref_pose = views().poses[4];
  const SE3 truth = ref_pose.inverse() * views().poses[5];
  const Prediction p = m.render(ref_pose, cur.K);
  const track::TrackOptions o;
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, cur.K, o);
  // Start 1 cm and 0.5 deg off the truth.
  const RefinementInput in = refinementInput(
      model, cur,
      SE3::exp((Vec6() << 0.008, -0.005, 0.003, 0.004, -0.006, 0.003).finished()) * truth);
  const RefinementResult r = refineAgainstModel(in, testOptions(), o);
  ASSERT_TRUE(r.applied) << r.message;
  EXPECT_GT(r.coverage, 0.5);
  EXPECT_NEAR(r.gain, 1.0, 0.01);
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.001);
  EXPECT_LT(rotationErrorDeg(r.T_prev_cur, truth), 0.05);
}

TEST(SurfelMap, TheFrameToFrameAnchorHoldsThePoseByItsWeight) {
  // refine_frame_weight: stage 5's frame-to-frame information anchors the refinement at its
  // motion. Started 1 cm / 0.5 deg off the truth (as if stage 5 had erred): without the anchor
  // the map's optimum (the truth), with a huge weight stage 5's motion, with weight 1 (the
  // previous frame about as informative as the map) in between.
  const SurfelMap m = fusedMap();
  const track::PyramidLevel& cur = views().pyramids[5].level(0);
  const track::PyramidLevel& prev = views().pyramids[4].level(0);
  const SE3 truth = views().poses[4].inverse() * views().poses[5];
  const track::TrackOptions o;
  const Prediction p = m.render(views().poses[4], cur.K);
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, cur.K, o);
  RefinementInput in = refinementInput(
      model, cur,
      SE3::exp((Vec6() << 0.008, -0.005, 0.003, 0.004, -0.006, 0.003).finished()) * truth);
  in.frame_reference = &prev;
  in.frame_labels = in.static_labels;
  in.frame_gamma = {1.0};
  const double start_error = translationError(in.initial, truth);
  auto solve = [&](double weight) {
    MapOptions mo = testOptions();
    mo.refine_frame_weight = weight;
    mo.refine_iterations = 20;
    const RefinementResult r = refineAgainstModel(in, mo, o);
    EXPECT_TRUE(r.applied) << r.message;
    return r.T_prev_cur;
  };
  const SE3 free = solve(0.0), held = solve(1e6), shared = solve(1.0);
  EXPECT_LT(translationError(free, truth), 0.001);
  EXPECT_LT(translationError(held, in.initial), 0.0002);
  const double e = translationError(shared, truth);
  std::printf("anchor weight 1: %.2f mm from the truth, start %.2f mm\n", 1000 * e,
              1000 * start_error);
  EXPECT_GT(e, 0.2 * start_error);
  EXPECT_LT(e, 0.9 * start_error);
  // The option is checked.
  MapOptions bad;
  bad.refine_frame_weight = -1.0;
  EXPECT_THROW(bad.validate(), core::ParameterError);
}

TEST(SurfelMap, RefinementTakesTheFramesExposureOut) {
  // The current frame 6 % brighter than the map (auto-exposure): without the gain, a textured
  // scene's photometric residuals would read the change as a motion.
  const SurfelMap m = fusedMap();
  const track::PyramidLevel& L = views().pyramids[5].level(0);
  const track::TrackOptions o;
  const track::PyramidLevel cur = track::buildLevel(L.grey * 1.06, L.depth, L.K, o);
  const SE3 truth = views().poses[4].inverse() * views().poses[5];
  const Prediction p = m.render(views().poses[4], L.K);
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, L.K, o);
  const RefinementInput in = refinementInput(
      model, cur,
      SE3::exp((Vec6() << 0.006, 0.004, -0.003, -0.003, 0.004, 0.002).finished()) * truth);
  const RefinementResult r = refineAgainstModel(in, testOptions(), o);
  ASSERT_TRUE(r.applied) << r.message;
  EXPECT_NEAR(r.gain, 1.06, 0.01);
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.001);
  EXPECT_LT(rotationErrorDeg(r.T_prev_cur, truth), 0.05);
}

TEST(SurfelMap, RefinementNeedsTheMapToCoverTheFrameAndStaysWithinItsGate) {
  const SurfelMap young = fusedMap(1);  // nothing stable yet
  const track::PyramidLevel& cur = views().pyramids[1].level(0);
  const track::TrackOptions o;
  const SE3 truth = views().poses[0].inverse() * views().poses[1];
  {
    const Prediction p = young.render(views().poses[0], cur.K);
    EXPECT_EQ(p.valid, 0);
    const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, cur.K, o);
    RefinementInput in;
    in.model = &model;
    in.cur = &cur;
    in.static_labels = cv::Mat(cur.depth.size(), CV_32SC1, cv::Scalar(0));
    in.initial = truth;
    const RefinementResult r = refineAgainstModel(in, testOptions(), o);
    EXPECT_FALSE(r.applied);
    EXPECT_NE(r.message.find("the map covers"), std::string::npos) << r.message;
    EXPECT_TRUE(r.T_prev_cur.matrix() == truth.matrix());
  }
  // A correction beyond the gate is refused: the map is right, the start 10 cm off.
  const SurfelMap m = fusedMap();
  const track::PyramidLevel& c5 = views().pyramids[5].level(0);
  const Prediction p = m.render(views().poses[4], c5.K);
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, c5.K, o);
  MapOptions tight = testOptions();
  tight.max_correction_translation = 0.002;
  const SE3 truth5 = views().poses[4].inverse() * views().poses[5];
  const SE3 start = SE3::exp((Vec6() << 0.006, 0.0, 0.0, 0.0, 0.0, 0.0).finished()) * truth5;
  RefinementInput in;
  in.model = &model;
  in.cur = &c5;
  in.static_labels = cv::Mat(c5.depth.size(), CV_32SC1, cv::Scalar(0));
  in.initial = start;
  const RefinementResult r = refineAgainstModel(in, tight, o);
  EXPECT_FALSE(r.applied);
  EXPECT_EQ(r.message, "the correction exceeds the gate");
  EXPECT_TRUE(r.T_prev_cur.matrix() == start.matrix());
  EXPECT_THROW(refineAgainstModel(RefinementInput{}, MapOptions{}, o), core::ParameterError);
}

TEST(SurfelMap, SegmentsThatMovedSinceTheyWereFusedNoLongerAgreeWithTheMap) {
  const SurfelMap m = fusedMap();
  const track::PyramidLevel& L = views().pyramids[5].level(0);
  const track::TrackOptions o;
  // Segment 0 the left half as rendered; segment 1 the right half pushed 15 cm away from the
  // camera (a surface that moved); segment 2 has no pixels.
  cv::Mat depth = L.depth.clone();
  const cv::Mat labels = halfLabels(depth.size());
  cv::Mat right = depth(rightHalf(depth.size()));
  cv::add(right, cv::Scalar(0.15), right, right > 0);  // holes stay holes
  const track::PyramidLevel cur = track::buildLevel(L.grey, depth, L.K, o);
  const Prediction p = m.render(views().poses[4], L.K);
  const track::PyramidLevel model = track::buildLevel(p.grey, p.depth, L.K, o);
  const SE3 truth = views().poses[4].inverse() * views().poses[5];
  const std::vector<SegmentAgreement> a = segmentAgreement(model, cur, labels, 3, truth, 2.5, o);
  ASSERT_EQ(a.size(), 3u);
  EXPECT_GT(a[0].pixels, 10000);
  EXPECT_GT(a[0].coverage, 0.5);
  EXPECT_GT(a[0].inliers, 0.9);
  EXPECT_GT(a[1].coverage, 0.3);
  EXPECT_LT(a[1].inliers, 0.05);
  // In sigmas of the depth noise: the agreeing half within the noise, the moved half far off.
  EXPECT_LT(a[0].mean_sigmas, 1.0);
  EXPECT_GT(a[1].mean_sigmas, 5.0);
  // The dynamic veto (kb 1.5 against the covered pixels' mean) takes the moved half out of a
  // static labelling and leaves the other; the static veto gives the agreeing half back.
  MapOptions mo;
  mo.dynamic_kb = 1.5;
  mo.static_veto = true;
  mo.veto_min_coverage = 0.3;  // the half that moved lands partly outside the prediction
  std::vector<double> gamma = {0.9, 0.9, 0.9};
  EXPECT_TRUE(applyDynamicVeto(a, mo, 0.5, gamma));
  EXPECT_EQ(gamma, (std::vector<double>{0.9, 0.0, 0.9}));
  gamma = {0.1, 0.1, 0.1};
  EXPECT_TRUE(applyStaticVeto(a, mo, 0.5, gamma));
  EXPECT_EQ(gamma, (std::vector<double>{0.5, 0.1, 0.1}));
  EXPECT_EQ(a[2].pixels, 0);
  EXPECT_EQ(a[2].coverage, 0.0);
}

TEST(SurfelMap, TheVetoesNeedCoverageAndTheDynamicOneAFloorAndAWeight) {
  MapOptions o;
  SegmentAgreement calm, off, uncovered;
  calm.pixels = off.pixels = uncovered.pixels = 1000;
  calm.coverage = off.coverage = 0.9;
  uncovered.coverage = 0.5;  // below veto_min_coverage 0.7
  calm.inliers = 0.95;
  off.inliers = 0.1;
  uncovered.inliers = 1.0;
  calm.mean_sigmas = 0.5;
  off.mean_sigmas = 1.8;
  uncovered.mean_sigmas = 1.0;
  const std::vector<SegmentAgreement> a = {calm, off, uncovered};
  std::vector<double> gamma = {1.0, 1.0, 1.0};
  EXPECT_FALSE(applyDynamicVeto(a, o, 0.5, gamma));  // dynamic_kb 0: off
  o.dynamic_kb = 1.5;
  // 1.8 sigma is above 1.5 x the mean over every covered pixel (1.5 x 2570 / 2300 = 1.68), the
  // uncovered segment's included, but below the 2-sigma floor.
  EXPECT_FALSE(applyDynamicVeto(a, o, 0.5, gamma));
  o.dynamic_min_sigmas = 1.0;
  EXPECT_TRUE(applyDynamicVeto(a, o, 0.5, gamma));
  EXPECT_EQ(gamma, (std::vector<double>{1.0, 0.0, 1.0}));  // the uncovered one is not judged
  gamma = {0.2, 0.2, 0.2};
  EXPECT_FALSE(applyStaticVeto(a, o, 0.5, gamma));  // static_veto off
  o.static_veto = true;
  EXPECT_TRUE(applyStaticVeto(a, o, 0.5, gamma));
  EXPECT_EQ(gamma, (std::vector<double>{0.5, 0.2, 0.2}));
}

TEST(SurfelMap, TheIntensityAgreementIsInSigmasAndCapped) {
  // The current view is the model itself, except that the right half is brighter by a full
  // grey range: at the identity every residual of the left half is 0 (to float rounding), the
  // right half's are far beyond the cap except along the seam, where the step itself is in
  // the gradient that widens the intensity noise.
  const track::PyramidLevel& L = views().pyramids[5].level(0);
  const track::TrackOptions o;
  cv::Mat grey = L.grey.clone();
  const cv::Mat labels = halfLabels(grey.size());
  grey(rightHalf(grey.size())) += 1.0f;
  const track::PyramidLevel model = track::buildLevel(L.grey, L.depth, L.K, o);
  const track::PyramidLevel cur = track::buildLevel(grey, L.depth, L.K, o);
  const std::vector<SegmentAgreement> a = segmentAgreement(model, cur, labels, 2, SE3(), 2.5, o);
  ASSERT_EQ(a.size(), 2u);
  EXPECT_GT(a[0].coverage, 0.9);
  EXPECT_LT(a[0].mean_photometric_sigmas, 1e-4);
  EXPECT_LT(a[1].mean_sigmas, 1e-4);  // the depth agrees on both halves
  EXPECT_GT(a[1].mean_photometric_sigmas, 0.99 * kPhotometricCapSigmas);
  EXPECT_LE(a[1].mean_photometric_sigmas, kPhotometricCapSigmas);
}

TEST(SurfelMap, TheKeyframeVetoJudgesAgainstTheStaticSegmentsMedian) {
  auto seg = [](double coverage, int pixels, double d, double p) {
    SegmentAgreement a;
    a.pixels = pixels;
    a.coverage = coverage;
    a.mean_sigmas = d;
    a.mean_photometric_sigmas = p;
    return a;
  };
  // Segments 0-2 static (gamma 0.9), 3-6 dynamic (0.1). Static: the reference is the
  // covered-pixel-weighted median, depth 2.0 (900 against 2700 covered pixels) and intensity 1.0;
  // the uncovered static segment 2 does not count. Dynamic: 3 clears (2.9 < 1.5 x 2.0, 1.4 < 1.5
  // x 1.0), 4 fails on depth, 5 on intensity, 6 is not covered enough to be judged.
  const std::vector<SegmentAgreement> a = {seg(0.9, 1000, 1.0, 0.5), seg(0.9, 3000, 2.0, 1.0),
                                           seg(0.5, 9000, 90, 90),   seg(0.9, 1000, 2.9, 1.4),
                                           seg(0.9, 1000, 3.1, 0.1), seg(0.9, 1000, 0.5, 1.6),
                                           seg(0.5, 1000, 0.0, 0.0)};
  const std::vector<double> before = {0.9, 0.9, 0.9, 0.1, 0.1, 0.1, 0.1};
  MapOptions o;
  std::vector<double> gamma = before;
  EXPECT_TRUE(applyKeyframeVeto(a, o, 0.5, gamma).empty());  // keyframe_veto_ratio 0: off
  EXPECT_EQ(gamma, before);
  o.keyframe_veto_ratio = 1.5;
  EXPECT_EQ(applyKeyframeVeto(a, o, 0.5, gamma), std::vector<int>{3});
  EXPECT_EQ(gamma, (std::vector<double>{0.9, 0.9, 0.9, 0.5, 0.1, 0.1, 0.1}));
  // Without intensity residuals (reference 0) the depth alone judges: 5 clears too.
  std::vector<SegmentAgreement> depth_only = a;
  for (SegmentAgreement& s : depth_only) s.mean_photometric_sigmas = 0.0;
  gamma = before;
  EXPECT_EQ(applyKeyframeVeto(depth_only, o, 0.5, gamma), (std::vector<int>{3, 5}));
  // Nothing static and covered: no reference, nothing judged.
  gamma = {0.1, 0.1, 0.1, 0.1, 0.1, 0.1, 0.1};
  EXPECT_TRUE(applyKeyframeVeto(a, o, 0.5, gamma).empty());
  o.keyframe_veto_ratio = -1.0;
  EXPECT_THROW(o.validate(), core::ParameterError);
  o.keyframe_veto_ratio = std::nan("");
  EXPECT_THROW(o.validate(), core::ParameterError);
}

TEST(SurfelMap, AYoungMapRendersOnlyBelowTheStableConfidence) {
  // One fused view: nothing is stable yet (default: ~9 observations), every surfel has the
  // confidence of one observation (at most 1).
  SurfelMap m{MapOptions{}};
  const track::PyramidLevel& L = views().pyramids[0].level(0);
  m.fuse(L, views().poses[0], ones(L), 0);
  EXPECT_EQ(m.render(views().poses[0], L.K).valid, 0);
  const Prediction young = m.render(views().poses[0], L.K, 0.0);
  EXPECT_GT(young.valid, static_cast<int>(0.8 * L.valid));
  EXPECT_EQ(m.render(views().poses[0], L.K, 1.5).valid, 0);
}

TEST(SurfelMap, ABoxThatLeavesIsRemovedByFreeSpace) {
  testing::MultibodyScene s = testing::twoBoxScene();
  const Views with = renderViews(s, 5);
  s.boxes.erase(s.boxes.begin());  // box a is carried away
  const Views without = renderViews(s, 4);
  SurfelMap m(testOptions());
  for (int k = 0; k < 5; ++k) {
    const track::PyramidLevel& L = with.pyramids[static_cast<size_t>(k)].level(0);
    m.fuse(L, with.poses[static_cast<size_t>(k)], ones(L), k);
  }
  // Surfels on box a: within its 0.8 m cube around (1.2, -0.7, 0.4), above the floor.
  auto onBox = [&]() {
    int n = 0;
    for (const Surfel& x : m.surfels()) {
      const Eigen::Vector3f d = x.position - Eigen::Vector3f(1.2f, -0.7f, 0.4f);
      if (d.cwiseAbs().maxCoeff() < 0.45f && x.position.z() > 0.03f) ++n;
    }
    return n;
  };
  const int before = onBox();
  ASSERT_GT(before, 1000);
  int freed = 0;
  for (int k = 0; k < 4; ++k) {
    const track::PyramidLevel& L = without.pyramids[static_cast<size_t>(k)].level(0);
    freed += m.fuse(L, without.poses[static_cast<size_t>(k)], ones(L), 5 + k).freed;
  }
  EXPECT_GT(freed, before / 2);
  EXPECT_LT(onBox(), before / 20) << "before " << before;
}

TEST(SurfelMap, UnstableSurfelsExpireAndWeightsBelowTheThresholdAreNotFused) {
  MapOptions o;
  o.unstable_frames = 3;
  SurfelMap m(o);
  const track::PyramidLevel& L = views().pyramids[0].level(0);
  // Half the weight threshold everywhere: nothing fused.
  EXPECT_EQ(m.fuse(L, views().poses[0], ones(L) * 0.25, 0).created, 0);
  const FusionStats first = m.fuse(L, views().poses[0], ones(L), 0);
  EXPECT_GT(first.created, 10000);
  EXPECT_EQ(m.stableCount(), 0);
  // Seen once and never again (the frames see nothing: zero weight): gone after the window.
  const cv::Mat none = ones(L) * 0.0;
  for (int k = 1; k <= 3; ++k) EXPECT_EQ(m.fuse(L, views().poses[0], none, k).expired, 0);
  EXPECT_EQ(m.fuse(L, views().poses[0], none, 4).expired, first.created);
  EXPECT_TRUE(m.surfels().empty());
  EXPECT_THROW(m.fuse(L, views().poses[0], cv::Mat(3, 3, CV_32FC1), 5), core::ParameterError);
}

TEST(SurfelMap, SameBitsForAnyThreadCountAndAPlyOfTheStableSurfels) {
  const int saved = cv::getNumThreads();
  cv::setNumThreads(1);
  const SurfelMap a = fusedMap();
  cv::setNumThreads(2);
  const SurfelMap b = fusedMap();
  cv::setNumThreads(saved);
  ASSERT_EQ(a.surfels().size(), b.surfels().size());
  for (size_t i = 0; i < a.surfels().size(); ++i) {
    ASSERT_TRUE(a.surfels()[i].position == b.surfels()[i].position) << i;
    ASSERT_EQ(a.surfels()[i].confidence, b.surfels()[i].confidence) << i;
  }
  // The prediction's bands see their splats in the same order for any thread count.
  const core::Intrinsics& K = views().pyramids[2].level(0).K;
  cv::setNumThreads(1);
  const Prediction p1 = a.render(views().poses[2], K);
  cv::setNumThreads(2);
  const Prediction p2 = a.render(views().poses[2], K);
  cv::setNumThreads(saved);
  ASSERT_GT(p1.valid, 0);
  EXPECT_EQ(cv::norm(p1.depth, p2.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(p1.grey, p2.grey, cv::NORM_INF), 0.0);
  const std::string dir = testing::makeTempDir("surfel-ply");
  const std::string path = dir + "/map.ply";
  a.writePly(path);
  std::ifstream f(path, std::ios::binary);
  const std::string bytes((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  const std::string end = "end_header\n";
  const size_t header = bytes.find(end);
  ASSERT_NE(header, std::string::npos);
  EXPECT_NE(bytes.find("element vertex " + std::to_string(a.stableCount()) + "\n"),
            std::string::npos);
  EXPECT_EQ(bytes.size() - header - end.size(), static_cast<size_t>(a.stableCount()) * (8 * 4 + 3));
  EXPECT_THROW(a.writePly(dir + "/no/such/dir/map.ply"), core::InputError);
}

}  // namespace
}  // namespace tessera::map
