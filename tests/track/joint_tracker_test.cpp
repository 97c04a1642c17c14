#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <limits>
#include <numeric>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
#include "slam/render/look_at.h"
#include "slam/track/dense_residuals.h"
#include "slam/track/ratio_gate.h"
#include "slam/track/segment_motion.h"
#include "tests/track/track_scene.h"

namespace tessera::track {
namespace {

using core::SE3;
using core::Vec3;
using core::Vec6;
using testing::rotationErrorDeg;
using testing::translationError;

TrackOptions tuned() { return TrackOptions(); }

const testing::TrackCase& staticCase() {
  static const testing::TrackCase c =
      testing::makeTrackCase(testing::sharedRenderer(), testing::staticScene());
  return c;
}

const testing::TrackCase& bigBoxCase() {
  static const testing::TrackCase c =
      testing::makeTrackCase(testing::sharedRenderer(), testing::bigBoxScene());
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

// The case's input with its stage-4 priors and the true camera motion as the odometry prior.
TrackInput inputWithTruePrior(const testing::TrackCase& c) {
  TrackInput in = c.input();
  in.priors = c.priors();
  in.odometry = c.pair.cameraMotion();
  return in;
}

// Every plane of at least `min_pixels` on box 1 dynamic, every one on the room static.
void expectBoxDynamicRoomStatic(const testing::TrackCase& c, const TrackResult& r,
                                int min_pixels = 0) {
  for (size_t i = 0; i < c.seg.planes.size(); ++i) {
    if (c.seg.planes[i].pixels < min_pixels) continue;
    if (c.gt_body[i] == 1) {
      EXPECT_LT(r.gamma[i], 0.5) << i << "\n" << report(c, r);
    } else if (c.gt_body[i] == 0) {
      EXPECT_GE(r.gamma[i], 0.5) << i << "\n" << report(c, r);
    }
  }
}

// The pixel loops use one logarithm for a pixel's two residuals; it must be the sum of the two
// single costs (up to rounding), a missing (NaN) residual adding nothing, at any scale.
TEST(CauchyPair, EqualsTheSumOfTheTwoCostsAndIgnoresMissingResiduals) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (double c : {1e-3, 0.05, 0.5, 3.0}) {
    for (double r1 : {0.0, 1e-6, -0.02, 0.3, -2.5, 40.0}) {
      for (double r2 : {0.0, 3e-7, 0.01, -1.0, 7.0}) {
        const double want = cauchy(r1, c) + cauchy(r2, c);
        EXPECT_NEAR(cauchyPair(r1, r2, c), want, 1e-14 * c * c + 1e-12 * want) << r1 << " " << r2;
      }
      EXPECT_NEAR(cauchyPair(r1, nan, c), cauchy(r1, c), 1e-14 * c * c + 1e-12 * cauchy(r1, c));
      EXPECT_NEAR(cauchyPair(nan, r1, c), cauchy(r1, c), 1e-14 * c * c + 1e-12 * cauchy(r1, c));
    }
    EXPECT_EQ(cauchyPair(nan, nan, c), 0.0);
  }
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
  expectBoxDynamicRoomStatic(c, r);
}

// What the priors buy: without body priors and odometry the dense residuals follow the box,
// which covers most of the view, and the background is declared dynamic.
TEST(JointTracker, BigMovingBoxWithoutPriorsFollowsTheBox) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = c.input();
  const SE3 truth = c.pair.cameraMotion();
  in.initial = SE3::exp((Vec6() << 0.004, 0.003, -0.003, 0.003, -0.004, 0.002).finished()) * truth;
  JointTracker tracker(tuned());
  const TrackResult r = tracker.track(in);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_GT(translationError(r.T_prev_cur, truth), 0.01) << report(c, r);
  EXPECT_GT(c.meanGamma(r, 1), 0.5) << report(c, r);
  EXPECT_LT(c.meanGamma(r, 0), 0.5) << report(c, r);
}

TEST(JointTracker, EstimateGammaFalseGivesAllOnesEvenWithPriors) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = c.input();
  in.priors = c.priors();
  TrackOptions o;
  o.estimate_gamma = false;
  const TrackResult r = JointTracker(o).track(in);
  ASSERT_EQ(r.gamma.size(), static_cast<size_t>(c.seg.numSegments()));
  for (double g : r.gamma) EXPECT_EQ(g, 1.0);
  EXPECT_EQ(r.static_share, 1.0);
  // Null segmentation is allowed in this mode.
  in.segmentation = nullptr;
  in.priors = {};
  const TrackResult r2 = JointTracker(o).track(in);
  EXPECT_TRUE(r2.valid);
  EXPECT_TRUE(r2.gamma.empty());
}

TEST(JointTracker, DeterministicForAnyThreadCount) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = c.input();
  in.priors = c.priors();
  in.odometry = SE3::exp((Vec6() << 0.004, 0.003, -0.003, 0.003, -0.004, 0.002).finished()) *
                c.pair.cameraMotion();
  in.initial = *in.odometry;
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const TrackResult a = JointTracker().track(in);
  cv::setNumThreads(2);
  const TrackResult b = JointTracker().track(in);
  const TrackResult b2 = JointTracker().track(in);
  cv::setNumThreads(threads);
  EXPECT_EQ(a.T_prev_cur.matrix(), b.T_prev_cur.matrix());
  EXPECT_EQ(a.gamma, b.gamma);
  EXPECT_EQ(b.gamma, b2.gamma);
  EXPECT_EQ(a.gauss_newton_iterations, b.gauss_newton_iterations);
  EXPECT_EQ(a.static_share, b.static_share);
}

TEST(JointTracker, PixelGammaMatchesGammaPerSegment) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = c.input();
  in.priors = c.priors();
  const TrackResult r = JointTracker().track(in);
  const cv::Mat pg = r.pixelGamma(c.seg);
  ASSERT_EQ(pg.size(), c.seg.segment_labels.size());
  ASSERT_EQ(pg.type(), CV_32FC1);
  int checked = 0;
  for (int v = 0; v < pg.rows; v += 3) {
    for (int u = 0; u < pg.cols; u += 3) {
      const int l = c.seg.segment_labels.at<int>(v, u);
      if (l < 0) {
        EXPECT_TRUE(std::isnan(pg.at<float>(v, u)));
      } else {
        EXPECT_EQ(pg.at<float>(v, u), static_cast<float>(r.gamma[static_cast<size_t>(l)]));
        ++checked;
      }
    }
  }
  EXPECT_GT(checked, 1000);
}

TEST(JointTracker, StaticShareIsThePixelShareOfStaticSegments) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = inputWithTruePrior(c);
  const TrackResult r = JointTracker().track(in);
  ASSERT_TRUE(r.valid);
  // Box pixels are dynamic: the static share is about the background's share.
  EXPECT_NEAR(r.static_share, 1.0 - c.dynamic_share, 0.1);
  EXPECT_NEAR(r.prior_weight, TrackOptions().lambda_prior * (1.0 - r.static_share), 1e-12);
}

// Kinect-like axial noise (sigma 1.5 x the solver's own noise law, independent per pixel and per
// frame) on the static scene: what real depth looks like to the residual rule.
testing::TrackCase noisyStaticCase() {
  testing::TrackCase c = staticCase();
  cv::RNG rng(6);
  const TrackOptions o;
  for (cv::Mat* d : {&c.pair.prev.depth, &c.pair.cur.depth}) {
    cv::Mat n = d->clone();
    for (int v = 0; v < n.rows; ++v) {
      float* z = n.ptr<float>(v);
      for (int u = 0; u < n.cols; ++u) {
        if (!(z[u] > 0)) continue;
        const double dz = z[u] - o.depth_noise_z0;
        z[u] +=
            static_cast<float>(rng.gaussian(1.5 * (o.depth_noise_a + o.depth_noise_b * dz * dz)));
      }
    }
    *d = n;
  }
  c.prev = FramePyramid::build(c.pair.prev.bgr, c.pair.prev.depth, c.pair.K, o);
  c.cur = FramePyramid::build(c.pair.cur.bgr, c.pair.cur.depth, c.pair.K, o);
  return c;
}

// The reliable-body agreement reward: a measured static body that agrees with the camera keeps
// its planes static on noisy depth, while a measured moving box is still found.
TEST(JointTracker, ReliableAgreementRewardKeepsNoisyStaticStaticAndFindsTheBox) {
  TrackOptions o = tuned();
  o.reliable_agreement_reward = 1.0;
  {
    const testing::TrackCase c = noisyStaticCase();
    TrackInput in = inputWithTruePrior(c);
    const TrackResult r = JointTracker(o).track(in);
    ASSERT_TRUE(r.valid) << r.message;
    EXPECT_GE(r.static_share, 0.95) << report(c, r);
    EXPECT_LT(translationError(r.T_prev_cur, c.pair.cameraMotion()), 0.003) << report(c, r);
    // The reward is what keeps this scene static: without it the same noise reads as motion.
    TrackOptions off = o;
    off.reliable_agreement_reward = 0.0;
    const TrackResult r0 = JointTracker(off).track(in);
    EXPECT_LT(r0.static_share, r.static_share) << report(c, r0);
  }
  {
    const testing::TrackCase& c = bigBoxCase();
    TrackInput in = inputWithTruePrior(c);
    const TrackResult r = JointTracker(o).track(in);
    ASSERT_TRUE(r.valid) << r.message;
    expectBoxDynamicRoomStatic(c, r);
  }
}

TEST(JointTracker, PlaneHistoryTermKeepsStillPlanesStaticAndMarksMovedOnesDynamic) {
  // The noisy static scene labels part of itself dynamic from one frame pair; a full window of
  // history with the static median d^2 (1.8) keeps every plane static, and a history of d^2 50
  // (a plane that moved ~7 sigma over the window) on the planes of one body marks them dynamic.
  TrackOptions o = tuned();
  o.history_weight = 1.0;
  const testing::TrackCase c = noisyStaticCase();
  TrackInput in = inputWithTruePrior(c);
  const size_t P = c.seg.planes.size();
  in.priors.history_frames.assign(P, o.history_window);
  in.priors.history_d2.assign(P, 1.8);
  const TrackResult still = JointTracker(o).track(in);
  ASSERT_TRUE(still.valid) << still.message;
  for (size_t i = 0; i < P; ++i) EXPECT_GE(still.gamma[i], 0.5) << i << "\n" << report(c, still);
  TrackOptions off = o;
  off.history_weight = 0.0;
  const TrackResult without = JointTracker(off).track(in);
  EXPECT_LT(without.static_share, still.static_share) << report(c, without);
  // Too short a history does nothing.
  in.priors.history_frames.assign(P, o.history_min_frames - 1);
  const TrackResult young = JointTracker(o).track(in);
  EXPECT_EQ(young.gamma, without.gamma);

  in.priors.history_frames.assign(P, o.history_window);
  in.priors.history_d2.assign(P, 1.8);
  ASSERT_GE(P, 2u);
  in.priors.history_d2[0] = 50.0;
  const TrackResult moved = JointTracker(o).track(in);
  ASSERT_TRUE(moved.valid) << moved.message;
  EXPECT_LT(moved.gamma[0], 0.5) << report(c, moved);
  EXPECT_LT(moved.gamma[0], still.gamma[0]);
}

// The evidence carried from the previous frame (temporal_decay): returned per segment, ignored
// when the decay is 0, and moving every gamma in its direction when on.
TEST(JointTracker, CarriedEvidenceIsReturnedAndShiftsGammaOnlyWhenOn) {
  const testing::TrackCase& c = bigBoxCase();
  TrackInput in = inputWithTruePrior(c);
  TrackOptions o = tuned();
  o.temporal_decay = 0.0;
  // +2 on every segment collapses the frame (static share < restart_static_share); the restart
  // would undo what this test measures (ACollapseFromCarriedEvidenceIsSolvedAgainWithoutIt).
  o.restart_static_share = 0.0;
  const TrackResult base = JointTracker(o).track(in);
  ASSERT_TRUE(base.valid) << base.message;
  ASSERT_EQ(base.evidence.size(), base.gamma.size());
  int finite = 0;
  for (double e : base.evidence) {
    if (std::isfinite(e)) {
      ++finite;
      EXPECT_LE(std::abs(e), o.temporal_clamp);
    }
  }
  EXPECT_GT(finite, static_cast<int>(c.seg.planes.size()) / 2);
  const size_t n = base.gamma.size();
  in.priors.carried_evidence.assign(n, 2.0);
  const TrackResult off = JointTracker(o).track(in);
  EXPECT_EQ(off.gamma, base.gamma);  // decay 0: carried evidence ignored, bit for bit
  o.temporal_decay = 0.5;
  const TrackResult dyn = JointTracker(o).track(in);
  in.priors.carried_evidence.assign(n, -2.0);
  const TrackResult stat = JointTracker(o).track(in);
  in.priors.carried_evidence.assign(n, std::numeric_limits<double>::quiet_NaN());
  const TrackResult none = JointTracker(o).track(in);
  EXPECT_EQ(none.gamma, base.gamma);  // NaN = nothing carried
  // The box's own evidence is far beyond the carried +-1, so only the room can move: toward
  // dynamic with positive carried evidence, and never away from static with negative.
  auto sum = [](const std::vector<double>& g) { return std::accumulate(g.begin(), g.end(), 0.0); };
  EXPECT_LT(sum(dyn.gamma), sum(base.gamma) - 0.5) << report(c, dyn);
  EXPECT_GE(sum(stat.gamma), sum(base.gamma)) << report(c, stat);
  for (size_t i = 0; i < n; ++i) {
    if (!std::isfinite(base.evidence[i])) continue;
    EXPECT_LE(dyn.gamma[i], stat.gamma[i] + 1e-12) << i;
  }
}

// computeSegmentResiduals (the ratio's residuals under the body priors) equals computeResiduals'
// output where a segment has the same motion, and is NaN where it has none.
TEST(DenseResiduals, SegmentResidualsEqualTheFullPassWhereTheMotionIsTheSame) {
  const testing::TrackCase& c = bigBoxCase();
  const TrackOptions o;
  const PyramidLevel& Lp = c.prev.level(1);
  const PyramidLevel& Lc = c.cur.level(1);
  const cv::Mat& L = c.seg.segment_labels;
  cv::Mat labels(Lc.depth.size(), CV_32SC1);
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      labels.at<int>(v, u) = L.at<int>(v * L.rows / labels.rows, u * L.cols / labels.cols);
    }
  }
  const LevelPixels px = collectPixels(Lp, Lc, labels, true, o);
  const SE3 T = c.pair.cameraMotion();
  Residuals full, part;
  computeResiduals(px, Lp, T, o, full);
  std::vector<std::optional<SE3>> per(static_cast<size_t>(c.seg.numSegments()));
  for (size_t i = 0; i < per.size(); i += 2) per[i] = T;  // every other segment
  computeSegmentResiduals(px, Lp, per, o, part);
  ASSERT_EQ(part.photometric.size(), full.photometric.size());
  int compared = 0;
  for (int k = 0; k < px.size(); ++k) {
    const size_t q = static_cast<size_t>(k);
    const bool has = per[static_cast<size_t>(px.segment[q])].has_value();
    for (auto [a, b] : {std::pair{part.photometric[q], full.photometric[q]},
                        std::pair{part.geometric[q], full.geometric[q]}}) {
      if (!has) {
        EXPECT_TRUE(std::isnan(a));
      } else if (std::isnan(b)) {
        EXPECT_TRUE(std::isnan(a));
      } else {
        EXPECT_EQ(a, b);
        ++compared;
      }
    }
  }
  EXPECT_GT(compared, 1000);
}

// The static pair with its body priors and a warm start 3 cm and 1.3 deg from the truth.
TrackInput farStartInput(const testing::TrackCase& c) {
  TrackInput in = c.input();
  in.priors = c.priors();
  in.initial = SE3::exp((Vec6() << 0.02, -0.015, 0.015, 0.015, -0.015, 0.01).finished()) *
               c.pair.cameraMotion();
  return in;
}

// initial_from_bodies: from the far warm start, the solve starts at the static body's prior
// (2 mm off) and ends at the truth; a body outside the odometry gate is never a candidate.
TEST(JointTracker, InitialFromBodiesStartsAtTheBestBodyPrior) {
  const testing::TrackCase& c = staticCase();
  const SE3 truth = c.pair.cameraMotion();
  TrackInput in = farStartInput(c);
  TrackOptions o = tuned();
  o.initial_from_bodies = true;
  const TrackResult r = JointTracker(o).track(in);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_TRUE(r.started_at_body_prior);
  EXPECT_LT(translationError(r.T_prev_cur, truth), 0.001) << report(c, r);
  EXPECT_GT(r.static_share, 0.97) << report(c, r);
  // The odometry prior at the far start: the body is ~3 scaled units (1 cm, 1.5 deg) away, outside
  // a gate of 0.6, so the solve starts where it was told.
  in.odometry = in.initial;
  o.initial_prior_gate = 0.6;
  const TrackResult g = JointTracker(o).track(in);
  EXPECT_FALSE(g.started_at_body_prior);
  // A motion model standing in for odometry gates nothing.
  in.odometry_measured = false;
  EXPECT_TRUE(JointTracker(o).track(in).started_at_body_prior);
  in.odometry_measured = true;
  o.initial_from_bodies = false;
  const TrackResult off = JointTracker(o).track(in);
  EXPECT_FALSE(off.started_at_body_prior);
  EXPECT_TRUE(off.T_prev_cur.matrix() == g.T_prev_cur.matrix());
}

// SegmentPriors::Body::start_T (TrackOptions::initial_from_dense_bodies in the system): a
// body's second estimate is a start candidate with its prior, admitted by the prior's gate.
// Here every prior sits at the far warm start, so only a start_T near the truth can move the
// start; without one nothing does.
TEST(JointTracker, ABodysStartOnlyMotionIsAStartCandidate) {
  const testing::TrackCase& c = staticCase();
  const SE3 truth = c.pair.cameraMotion();
  TrackInput in = farStartInput(c);
  for (auto& b : in.priors.bodies) b.T = in.initial;
  TrackOptions o = tuned();
  o.initial_from_bodies = true;
  EXPECT_FALSE(JointTracker(o).track(in).started_at_body_prior);
  for (auto& b : in.priors.bodies) {
    b.start_T = SE3::exp((Vec6() << 0.002, 0.0, -0.001, 0.0, 0.001, 0.0).finished()) * truth;
  }
  EXPECT_TRUE(JointTracker(o).track(in).started_at_body_prior);
  // The odometry gate judges the body by its prior: odometry near the truth leaves the priors
  // at the far start outside it, and their start_T with them.
  in.odometry = truth;
  o.initial_prior_gate = 0.6;
  EXPECT_FALSE(JointTracker(o).track(in).started_at_body_prior);
}

// ratio_gates_rho: a static body whose keypoint prior is 2 cm off (4 sigma of its covariance)
// makes G_p call the room dynamic; its prior does not explain the room's pixels better than xi_c,
// so the gate drops that claim. The big box, whose prior does explain it, is still found.
TEST(JointTracker, RatioGateDropsAStaticBodysBiasedPriorButKeepsTheBox) {
  const testing::TrackCase& c = staticCase();
  TrackInput in = c.input();
  in.priors = c.priors(0.02, 0.3, 0.005, 0.3);
  in.odometry = c.pair.cameraMotion();
  TrackOptions o = tuned();
  o.ratio_gates_rho = false;
  const TrackResult ungated = JointTracker(o).track(in);
  o.ratio_gates_rho = true;
  const TrackResult gated = JointTracker(o).track(in);
  ASSERT_TRUE(gated.valid) << gated.message;
  EXPECT_LT(ungated.static_share, 0.5) << report(c, ungated);
  EXPECT_GT(gated.static_share, 0.97) << report(c, gated);
  // The xi step still feels the biased prior through G_p's pull on the static planes (the gate
  // acts in the gamma step only): 3.5 mm here (2.2 mm with the intensity temporal pre-weight,
  // off since session 16), against 20 mm of prior error.
  EXPECT_LT(translationError(gated.T_prev_cur, c.pair.cameraMotion()), 0.004) << report(c, gated);

  const testing::TrackCase& b = bigBoxCase();
  TrackInput bin = inputWithTruePrior(b);
  const TrackResult box = JointTracker(o).track(bin);
  ASSERT_TRUE(box.valid) << box.message;
  expectBoxDynamicRoomStatic(b, box);
}

// ratioGateKeepsClaim (ratio_min_discrimination): a plane whose pixels discriminate judges
// G_p's claim by its own ratio; one whose pixels cannot is judged by its body's pooled ratio,
// which must be clear; no ratio leaves the claim unchecked; threshold 0 is the plain gate.
TEST(RatioGate, APlaneThatCannotJudgeFollowsItsBodysClearVerdict) {
  EXPECT_TRUE(ratioGateKeepsClaim(0.5, 1.0, -1.0, 0.3));    // discriminates, confirms
  EXPECT_FALSE(ratioGateKeepsClaim(-0.5, 1.0, 2.0, 0.3));   // discriminates, refutes
  EXPECT_TRUE(ratioGateKeepsClaim(-0.05, 0.2, 1.1, 0.3));   // a sliding side of a confirmed box
  EXPECT_FALSE(ratioGateKeepsClaim(0.05, 0.2, 0.1, 0.3));   // chance > 0, the body is unclear
  EXPECT_FALSE(ratioGateKeepsClaim(-0.05, 0.2, 0.3, 0.3));  // the body must exceed it
  EXPECT_TRUE(ratioGateKeepsClaim(std::nan(""), 0.0, 0.0, 0.3));
  EXPECT_TRUE(ratioGateKeepsClaim(0.05, 0.2, -1.0, 0.0));  // off: the plane's own sign
  EXPECT_FALSE(ratioGateKeepsClaim(-0.05, 0.2, 1.1, 0.0));
  // The margin (ratio_margin_quantile): a judging plane's ratio must exceed it; a plane that
  // cannot judge is still judged by its body.
  EXPECT_FALSE(ratioGateKeepsClaim(0.05, 1.0, 2.0, 0.3, 0.06));  // within the frame's chance
  EXPECT_TRUE(ratioGateKeepsClaim(0.5, 1.0, -1.0, 0.3, 0.06));
  EXPECT_TRUE(ratioGateKeepsClaim(-0.05, 0.2, 1.1, 0.3, 0.5));
  EXPECT_TRUE(ratioGateKeepsClaim(std::nan(""), 1.0, 0.0, 0.3, 0.5));
}

// ownMotionMargin (core::weightedQuantile has its own test): floored at 0, 0 without samples.
TEST(RatioGate, TheMarginIsTheStaticPlanesOwnRatioQuantileFlooredAtZero) {
  EXPECT_EQ(ownMotionMargin({}, 0.75), 0.0);
  EXPECT_EQ(ownMotionMargin({{std::nan(""), 100.0}}, 0.75), 0.0);
  EXPECT_EQ(ownMotionMargin({{-0.02, 100.0}, {-0.01, 50.0}}, 0.75), 0.0);
  EXPECT_EQ(ownMotionMargin({{-0.02, 100.0}, {0.06, 300.0}, {0.3, 100.0}}, 0.75), 0.06);
}

// The discrimination on the rendered room: the largest plane gets a body of its own whose prior
// is 1 cm off (3 sigma with the covariance floor), along the plane (its depth sees the two
// motions alike, only its texture differs: discrimination 0.26 E^, below 0.3) or along its
// normal (its depth refutes the prior: 0.88). Neither claim survives, with the check or without:
// the refuted one by the plane's pixels, the other by its body, which has no confirming plane.
// The big box, whose body's prior its pixels confirm (ratio 1.37), stays dynamic under the check
// (BigMovingBoxWithPriors, default options).
TEST(JointTracker, RatioGateWithDiscriminationKeepsTheRoomStatic) {
  const testing::TrackCase& c = staticCase();
  size_t big = 0;
  for (size_t i = 0; i < c.seg.planes.size(); ++i) {
    if (c.seg.planes[i].pixels > c.seg.planes[big].pixels) big = i;
  }
  const core::Vec3 n = c.seg.planes[big].normal;
  const core::Vec3 along = n.unitOrthogonal();
  auto solve = [&](const core::Vec3& offset, double min_discrimination) {
    TrackInput in = c.input();
    in.priors = c.priors(0.0, 0.0, 0.001, 0.3);
    in.odometry = c.pair.cameraMotion();
    SegmentPriors::Body own = in.priors.bodies[0];
    own.T = SE3(Eigen::Matrix3d::Identity(), 0.01 * offset) * c.pair.cameraMotion();
    in.priors.bodies.push_back(own);
    in.priors.body_of_plane[big] = static_cast<int>(in.priors.bodies.size()) - 1;
    TrackOptions o = tuned();
    o.ratio_min_discrimination = min_discrimination;
    const TrackResult r = JointTracker(o).track(in);
    EXPECT_TRUE(r.valid) << r.message;
    return r;
  };
  for (const core::Vec3& offset : {along, n}) {
    for (double t : {0.0, 0.3}) {
      const TrackResult r = solve(offset, t);
      EXPECT_GE(r.gamma[big], 0.5) << "threshold " << t << "\n" << report(c, r);
      EXPECT_GT(r.static_share, 0.97) << report(c, r);
    }
  }
}

// Every plane's own dense motion on the pair (the system's stage 3 does the same), from `start`.
std::vector<std::optional<SE3>> planeMotions(const testing::TrackCase& c, const SE3& start) {
  const int P = static_cast<int>(c.seg.planes.size());
  const std::vector<SegmentMotion> m =
      estimateSegmentMotions(c.prev, c.cur, c.seg.segment_labels, P,
                             std::vector<SE3>(static_cast<size_t>(P), start), TrackOptions{});
  std::vector<std::optional<SE3>> out(static_cast<size_t>(P));
  for (int i = 0; i < P; ++i) {
    if (m[static_cast<size_t>(i)].valid) out[static_cast<size_t>(i)] = m[static_cast<size_t>(i)].T;
  }
  return out;
}

// The margin measured from the planes' own motions on the renders: the room's own motions are
// xi_c's up to noise, so the margin is ~0 and the big box (its body's prior confirmed by its
// faces at 1.37) keeps its labels and the very same motion. The room with the biased static body
// of RatioGateDropsAStaticBodysBiasedPrior stays static (a guard only: the margin can drop
// claims, not add them). Where the margin changes a label (the real kitchen's chance ratios) is
// measured in docs/track.md "Session 23", not here: the renders have no sensor model error.
TEST(JointTracker, RatioMarginFromOwnMotionsKeepsTheBoxAndTheRoom) {
  TrackOptions o = tuned();
  o.ratio_margin_quantile = 0.5;
  const testing::TrackCase& b = bigBoxCase();
  TrackInput bin = inputWithTruePrior(b);
  bin.priors.plane_motions = planeMotions(b, b.pair.cameraMotion());
  const TrackResult box = JointTracker(o).track(bin);
  ASSERT_TRUE(box.valid) << box.message;
  expectBoxDynamicRoomStatic(b, box);
  o.ratio_margin_quantile = 0.0;
  const TrackResult off = JointTracker(o).track(bin);
  EXPECT_TRUE(off.T_prev_cur.matrix() == box.T_prev_cur.matrix());

  const testing::TrackCase& c = staticCase();
  TrackInput in = c.input();
  in.priors = c.priors(0.02, 0.3, 0.005, 0.3);
  in.odometry = c.pair.cameraMotion();
  in.priors.plane_motions = planeMotions(c, c.pair.cameraMotion());
  o.ratio_margin_quantile = 0.5;
  const TrackResult room = JointTracker(o).track(in);
  ASSERT_TRUE(room.valid) << room.message;
  EXPECT_GT(room.static_share, 0.97) << report(c, room);
}

TEST(JointTracker, NullOrMismatchedInputThrows) {
  const testing::TrackCase& c = staticCase();
  JointTracker tracker;
  TrackInput in = c.input();
  in.prev = nullptr;
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.segmentation = nullptr;
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  // Pyramids of different sizes (a QVGA input would give the same levels as VGA: allowed).
  const FramePyramid small = FramePyramid::build(cv::Mat(384, 512, CV_8UC3, cv::Scalar::all(9)),
                                                 cv::Mat(384, 512, CV_32FC1, cv::Scalar(1.0f)),
                                                 c.pair.K.scaled(0.8), TrackOptions());
  in = c.input();
  in.prev = &small;
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  // Priors that do not fit the segmentation.
  in = c.input();
  in.priors.body_of_plane.assign(c.seg.planes.size() + 1, -1);
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.priors.body_of_plane.assign(c.seg.planes.size(), 0);  // body 0 does not exist
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.priors.plane_edge_b.assign(c.seg.plane_graph.edges.size() + 3, 1.0);
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.priors.history_d2.assign(c.seg.planes.size() + 1, 0.0);
  in.priors.history_frames.assign(c.seg.planes.size() + 1, 1);
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.priors.plane_motions.assign(c.seg.planes.size() - 1, SE3());
  EXPECT_THROW(tracker.track(in), core::ParameterError);
  in = c.input();
  in.priors.plane_motions.assign(c.seg.planes.size(), std::nullopt);
  in.priors.plane_motions[0] =
      SE3(2.0 * core::Mat3::Identity(), core::Vec3::Zero());  // no rotation
  EXPECT_THROW(tracker.track(in), core::ParameterError);
}

TEST(JointTracker, NoValidDepthIsInvalidWithMessageAndFallsBackToThePrior) {
  const testing::TrackCase& c = staticCase();
  cv::Mat nan_depth(c.pair.cur.depth.size(), CV_32FC1,
                    cv::Scalar(std::numeric_limits<float>::quiet_NaN()));
  const FramePyramid empty =
      FramePyramid::build(c.pair.cur.bgr, nan_depth, c.pair.K, TrackOptions());
  TrackInput in = c.input();
  in.cur = &empty;
  TrackOptions o;
  o.estimate_gamma = false;
  in.segmentation = nullptr;
  const SE3 prior = SE3::exp((Vec6() << 0.01, 0, 0, 0, 0, 0).finished());
  in.odometry = prior;
  const TrackResult r = JointTracker(o).track(in);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("no valid depth"), std::string::npos) << r.message;
  EXPECT_EQ(r.T_prev_cur.matrix(), prior.matrix());
}

TEST(JointTracker, NaNDepthPatchesAreIgnored) {
  const testing::TrackCase& c = staticCase();
  cv::Mat depth = c.pair.cur.depth.clone();
  depth(cv::Rect(100, 100, 200, 150)).setTo(std::numeric_limits<float>::quiet_NaN());
  const FramePyramid cur = FramePyramid::build(c.pair.cur.bgr, depth, c.pair.K, TrackOptions());
  TrackInput in = c.input();
  in.cur = &cur;
  TrackOptions o;
  o.estimate_gamma = false;
  const TrackResult r = JointTracker(o).track(in);
  ASSERT_TRUE(r.valid) << r.message;
  EXPECT_LT(translationError(r.T_prev_cur, c.pair.cameraMotion()), 0.001);
}

TEST(JointTracker, TooFewValidPixelsIsInvalid) {
  const testing::TrackCase& c = staticCase();
  cv::Mat depth(c.pair.cur.depth.size(), CV_32FC1, cv::Scalar(0.0f));
  c.pair.cur.depth(cv::Rect(300, 200, 20, 20)).copyTo(depth(cv::Rect(300, 200, 20, 20)));
  const FramePyramid cur = FramePyramid::build(c.pair.cur.bgr, depth, c.pair.K, TrackOptions());
  TrackInput in = c.input();
  in.cur = &cur;
  in.segmentation = nullptr;
  TrackOptions o;
  o.estimate_gamma = false;
  const TrackResult r = JointTracker(o).track(in);
  EXPECT_FALSE(r.valid);
  EXPECT_NE(r.message.find("valid residual pixels"), std::string::npos) << r.message;
  EXPECT_EQ(r.T_prev_cur.matrix(), in.initial.matrix());
}

// TrackOptions::restart_static_share: evidence carried from a collapsed frame (+temporal_clamp on
// every segment) makes every segment of a static scene dynamic; the restart solves the frame
// again without it and keeps the room static, and only a collapse triggers it.
TEST(JointTracker, ACollapseFromCarriedEvidenceIsSolvedAgainWithoutIt) {
  const testing::TrackCase& c = staticCase();
  TrackInput in = c.input();
  in.priors = c.priors();
  in.odometry = c.pair.cameraMotion();
  TrackOptions o = tuned();
  const TrackResult base = JointTracker(o).track(in);
  ASSERT_TRUE(base.valid) << base.message;
  EXPECT_FALSE(base.restarted);
  EXPECT_EQ(base.restarts, 0);
  EXPECT_GT(base.static_share, 0.95) << report(c, base);

  in.priors.carried_evidence.assign(base.gamma.size(), o.temporal_clamp);
  o.restart_static_share = 0.0;
  const TrackResult collapsed = JointTracker(o).track(in);
  EXPECT_LT(collapsed.static_share, 0.05) << report(c, collapsed);
  EXPECT_FALSE(collapsed.restarted);
  EXPECT_EQ(collapsed.restarts, 0);

  o.restart_static_share = TrackOptions().restart_static_share;
  const TrackResult restarted = JointTracker(o).track(in);
  ASSERT_TRUE(restarted.valid) << restarted.message;
  EXPECT_TRUE(restarted.restarted);
  EXPECT_EQ(restarted.restarts, 1);  // the first restart (same start, nothing carried) holds
  EXPECT_GT(restarted.static_share, 0.95) << report(c, restarted);
  // Without the carried evidence the restart is the frame's own solve, bit for bit, apart from
  // the evidence it returns (which includes nothing carried either).
  EXPECT_EQ(restarted.gamma, base.gamma);
  EXPECT_TRUE(restarted.T_prev_cur.matrix() == base.T_prev_cur.matrix());
}

}  // namespace
}  // namespace tessera::track
