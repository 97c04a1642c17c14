// Stage 4's pairwise relative-motion history (relative_motion_history.h, MultimotionOptions::
// history_decay) on synthetic plane observations: its statistic stays chi-square for planes that
// move together, grows for a slow mover that one frame pair cannot see, follows the plane
// association in either order, restarts where a track breaks, and leaves dense terms out.
#include "slam/motion/relative_motion_history.h"

#include <gtest/gtest.h>

#include <random>

#include "slam/core/error.h"
#include "slam/motion/multimotion.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_motion_cost.h"
#include "tests/motion/chi_square.h"
#include "tests/motion/synthetic_planes.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;
using testing::motionOf;
using testing::Patch;
using testing::syntheticObservation;

Patch floorPatch() {
  Patch p;
  p.centre = Vec3(0, 0.8, 2.6);
  p.axis_u = Vec3::UnitX();
  p.axis_v = Vec3::UnitZ();
  p.half_u = 1.5;
  p.half_v = 1.0;
  return p;
}

// A 0.6 m box front standing on the floor, 2.5 m away.
Patch boxPatch() {
  Patch p;
  p.centre = Vec3(0.3, 0.5, 2.5);
  p.half_u = 0.3;
  p.half_v = 0.3;
  return p;
}

// One frame pair: the floor (plane 0, static, 150 keypoints) and the box (plane 1, 40 keypoints)
// with egocentric motions Tc and Tb; a random camera motion of a few mm / tenths of a degree.
std::vector<PlaneObservation> framePair(const SE3& Tc, const SE3& Tb, std::mt19937& rng) {
  testing::SyntheticOptions floor_opt, box_opt;
  floor_opt.keypoints = 150;
  box_opt.keypoints = 40;
  return {syntheticObservation(floorPatch(), Tc, 0, floor_opt, rng),
          syntheticObservation(boxPatch(), Tb, 1, box_opt, rng)};
}

SE3 randomCamera(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return motionOf(0.004 * u(rng), 0.002 * u(rng), 0.01 + 0.004 * u(rng), 0.2 * u(rng), 0.5 * u(rng),
                  0.1 * u(rng));
}

// The box's egocentric motion when it slides by `step` (metres, camera x) per frame relative to
// the world: T = Tc M, M the box's motion in the current camera frame.
SE3 slidingBox(const SE3& Tc, double step) {
  return Tc * SE3(core::Mat3::Identity(), Vec3(step, 0, 0));
}

TEST(RelativeMotionHistory, StaysChiSquareForPlanesThatMoveTogether) {
  const PlaneMotionOptions po;
  std::vector<double> d2;
  for (int run = 0; run < 40; ++run) {
    std::mt19937 rng(100 + run);
    RelativeMotionHistory h;
    for (int t = 0; t < 25; ++t) {
      const SE3 Tc = randomCamera(rng);
      const std::vector<PlaneObservation> obs = framePair(Tc, Tc, rng);
      const std::vector<PlaneMotion> m = estimatePlaneMotions(obs, po, {}, false);
      h = RelativeMotionHistory::update(t ? &h : nullptr, obs, m, 0.9, Tc.rotation(), po);
    }
    ASSERT_NE(h.pair(0, 1), nullptr);
    EXPECT_EQ(h.pair(0, 1)->frames, 25);
    d2.push_back(h.statistic(0, 1));
  }
  testing::expectChiSquare6(d2);
}

TEST(RelativeMotionHistory, SeparatesASlowMoverThatOneFramePairCannot) {
  // The box slides 2 mm per frame: about 1.5 of its own motion's standard deviations, so the
  // per-frame f of eq. 3 stays near its no-motion level and the box merges with the floor:
  // through their E_p edge when they touch, through the disconnected-body merge when they do
  // not. The history must keep them apart on both paths.
  MultimotionOptions with, without;
  with.history_decay = 0.9;
  without.history_decay = 0.0;
  with.parallel = without.parallel = false;
  // The 40-keypoint box fixes its translation to only about 2 cm (rotation and translation of a
  // small face trade off): at the default 2 cm it takes part in the disconnected merge in about
  // half the frames (29 of 60 stayed apart without the history); 5 cm lets it in every frame,
  // which is the path under test.
  with.merge_disconnected_max_sigma = without.merge_disconnected_max_sigma = 0.05;
  const segment::RegionGraph touching = testing::graphOf(2, {{0, 1}});
  const segment::RegionGraph apart = testing::graphOf(2, {});
  int apart_with[2] = {0, 0}, apart_without[2] = {0, 0}, frames = 0;
  for (int run = 0; run < 4; ++run) {
    std::mt19937 rng(7 + run);
    RelativeMotionHistory h;
    for (int t = 0; t < 30; ++t) {
      const SE3 Tc = randomCamera(rng);
      const std::vector<PlaneObservation> obs = framePair(Tc, slidingBox(Tc, 0.002), rng);
      const RelativeMotionHistory* previous = t ? &h : nullptr;
      const MultimotionResult a[2] = {segmentMultimotion(obs, touching, with, Tc, previous),
                                      segmentMultimotion(obs, apart, with, Tc, previous)};
      const MultimotionResult b[2] = {segmentMultimotion(obs, touching, without, Tc),
                                      segmentMultimotion(obs, apart, without, Tc)};
      EXPECT_EQ(b[0].history.planes(), 0);  // off: nothing kept
      h = a[0].history;
      if (t < 15) continue;  // the window fills over ~1 / (1 - decay) frames
      ++frames;
      for (int g = 0; g < 2; ++g) {
        apart_with[g] += a[g].body_of_plane[0] != a[g].body_of_plane[1];
        apart_without[g] += b[g].body_of_plane[0] != b[g].body_of_plane[1];
      }
    }
  }
  for (int g = 0; g < 2; ++g) {
    // Measured: 53 of 60 frames apart with the history, 0 without, on either path.
    EXPECT_GE(apart_with[g], frames * 4 / 5) << (g ? "apart " : "touching ") << apart_with[g];
    EXPECT_LE(apart_without[g], frames / 5) << (g ? "apart " : "touching ") << apart_without[g];
  }
}

TEST(RelativeMotionHistory, FollowsTheAssociationInEitherOrder) {
  const PlaneMotionOptions po;
  std::mt19937 rng(3);
  std::vector<std::vector<PlaneObservation>> frames;
  std::vector<SE3> cams;
  for (int t = 0; t < 6; ++t) {
    cams.push_back(randomCamera(rng));
    frames.push_back(framePair(cams.back(), slidingBox(cams.back(), 0.003), rng));
  }
  // The same data, once with the planes in their order in every frame, once with the two
  // planes swapped in the odd frames (the association says so).
  RelativeMotionHistory straight, swapped;
  for (int t = 0; t < 6; ++t) {
    std::vector<PlaneObservation> a = frames[t];
    std::vector<PlaneObservation> b = {frames[t][1], frames[t][0]};
    const bool odd = t % 2 == 1;
    if (!odd) b = a;
    for (std::size_t i = 0; i < b.size(); ++i) {
      b[i].plane = static_cast<int>(i);
      // Previous frame's order: swapped when t - 1 was odd.
      const int original = odd ? 1 - static_cast<int>(i) : static_cast<int>(i);
      b[i].prev_plane = (t - 1) % 2 == 1 ? 1 - original : original;
    }
    const std::vector<PlaneMotion> ma = estimatePlaneMotions(a, po, {}, false);
    const std::vector<PlaneMotion> mb = estimatePlaneMotions(b, po, {}, false);
    straight =
        RelativeMotionHistory::update(t ? &straight : nullptr, a, ma, 0.9, cams[t].rotation(), po);
    swapped =
        RelativeMotionHistory::update(t ? &swapped : nullptr, b, mb, 0.9, cams[t].rotation(), po);
    EXPECT_NEAR(swapped.statistic(0, 1), straight.statistic(0, 1),
                1e-6 * (1.0 + straight.statistic(0, 1)))
        << "frame " << t;
    EXPECT_EQ(swapped.pair(0, 1)->frames, t + 1);
  }
  // The sum is plane j relative to i: the swapped frame's sum is the straight one negated.
  EXPECT_TRUE(swapped.pair(0, 1)->sum.isApprox(-straight.pair(0, 1)->sum, 1e-6));
}

TEST(RelativeMotionHistory, RestartsWhereATrackBreaksAndSkipsUnmeasuredPlanes) {
  const PlaneMotionOptions po;
  std::mt19937 rng(11);
  RelativeMotionHistory h;
  for (int t = 0; t < 5; ++t) {
    const SE3 Tc = randomCamera(rng);
    std::vector<PlaneObservation> obs = framePair(Tc, slidingBox(Tc, 0.003), rng);
    if (t == 4) obs[1].prev_plane = -1;  // the box's track breaks
    const std::vector<PlaneMotion> m = estimatePlaneMotions(obs, po, {}, false);
    const RelativeMotionHistory next =
        RelativeMotionHistory::update(t ? &h : nullptr, obs, m, 0.9, Tc.rotation(), po);
    EXPECT_EQ(next.pair(0, 1)->frames, t == 4 ? 1 : t + 1);
    if (t == 4) {
      // A fresh pair: this frame's relative motion alone.
      const RelativeMotionHistory alone =
          RelativeMotionHistory::update(nullptr, obs, m, 0.9, Tc.rotation(), po);
      EXPECT_DOUBLE_EQ(next.statistic(0, 1), alone.statistic(0, 1));
    }
    h = next;
  }
  // A plane without a measured motion has no pairs.
  std::vector<PlaneObservation> obs = framePair(SE3(), SE3(), rng);
  obs[1].status = PlaneMotionStatus::kUnknown;
  const std::vector<PlaneMotion> m = estimatePlaneMotions(obs, po, {}, false);
  const RelativeMotionHistory u = RelativeMotionHistory::update(&h, obs, m, 0.9, {}, po);
  EXPECT_EQ(u.pair(0, 1), nullptr);
  EXPECT_EQ(u.statistic(1, 0), 0.0);
  EXPECT_EQ(u.pair(0, 0), nullptr);
  EXPECT_EQ(u.pair(0, 7), nullptr);
  // Bad input.
  EXPECT_THROW(RelativeMotionHistory::update(nullptr, obs, m, 1.0, {}, po), core::ParameterError);
  EXPECT_THROW(RelativeMotionHistory::update(nullptr, obs, {m[0]}, 0.9, {}, po),
               core::ParameterError);
  MultimotionOptions bad;
  bad.history_decay = 1.0;
  EXPECT_THROW(bad.validate(), core::ParameterError);
}

TEST(RelativeMotionHistory, CarriesTheSumsIntoTheNextCameraFrame) {
  // Two noiseless planes; in the first step plane 1 is 5 mm along camera x ahead of plane 0,
  // then the camera turns by 30 deg about its y axis and the planes move together. The old
  // relative motion, seen from the turned camera, is R^T of itself, times the decay.
  const PlaneMotionOptions po;
  std::vector<PlaneObservation> obs(2);
  for (int i = 0; i < 2; ++i) {
    obs[i].plane = obs[i].prev_plane = i;
    obs[i].status = PlaneMotionStatus::kMeasured;
  }
  std::vector<PlaneMotion> m(2);
  for (PlaneMotion& p : m) p.own_information = 1e8 * core::Mat6::Identity();
  const SE3 turn = motionOf(0, 0, 0, 0, 30, 0);
  m[1].own_T = SE3(core::Mat3::Identity(), Vec3(0.005, 0, 0));
  const RelativeMotionHistory first =
      RelativeMotionHistory::update(nullptr, obs, m, 0.5, turn.rotation(), po);
  EXPECT_NEAR(first.pair(0, 1)->sum(0), 0.005, 1e-12);
  m[0].own_T = m[1].own_T = turn;
  const RelativeMotionHistory second =
      RelativeMotionHistory::update(&first, obs, m, 0.5, core::Mat3::Identity(), po);
  const Vec3 expected = 0.5 * turn.rotation().transpose() * Vec3(0.005, 0, 0);
  EXPECT_TRUE(second.pair(0, 1)->sum.head<3>().isApprox(expected, 1e-9))
      << second.pair(0, 1)->sum.transpose();
  EXPECT_NEAR(second.pair(0, 1)->sum.tail<3>().norm(), 0.0, 1e-12);
}

TEST(RelativeMotionHistory, LeavesTheDenseTermOut) {
  // A plane whose dense term says 1 cm more than its keypoints: the history's evidence is the
  // keypoints' (and plane term's) own solve and information, as if there were no dense term.
  const PlaneMotionOptions po;
  std::mt19937 rng(5);
  const SE3 Tc = motionOf(0.003, 0.0, 0.01, 0.0, 0.4, 0.0);
  testing::SyntheticOptions so;
  so.keypoints = 60;
  const PlaneObservation plain = syntheticObservation(boxPatch(), Tc, 0, so, rng);
  PlaneObservation with_dense = plain;
  with_dense.dense = makeDenseMotionTerm(SE3(core::Mat3::Identity(), Vec3(0.01, 0, 0)) * Tc,
                                         1e6 * core::Mat6::Identity(), po);
  ASSERT_TRUE(with_dense.dense.has_value());
  const PlaneMotion m_plain = estimatePlaneMotions({plain}, po, {}, false)[0];
  const PlaneMotion m_dense = estimatePlaneMotions({with_dense}, po, {}, false)[0];
  ASSERT_GT(testing::translationError(m_dense.own_T, m_plain.own_T), 0.002);
  const PlaneEvidence e = keypointEvidence(with_dense, m_dense, po);
  EXPECT_LT(testing::translationError(e.T, m_plain.own_T), 1e-5);
  EXPECT_LT(testing::rotationErrorDeg(e.T, m_plain.own_T), 1e-4);
  EXPECT_TRUE(e.information.isApprox(m_plain.own_information, 1e-2));
  // Without a dense term: the plane's own motion and information, unchanged.
  const PlaneEvidence same = keypointEvidence(plain, m_plain, po);
  EXPECT_TRUE(same.T.log().isApprox(m_plain.own_T.log()));
  EXPECT_EQ(same.information, m_plain.own_information);
  // Too few keypoints beside a dense term: no evidence.
  PlaneObservation sparse = with_dense;
  sparse.pairs.resize(2);
  EXPECT_EQ(keypointEvidence(sparse, m_dense, po).information, core::Mat6::Zero());
}

}  // namespace
}  // namespace tessera::motion
