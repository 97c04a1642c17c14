// Stage 3's dense evidence as the pipeline attaches it (system/dense_plane_terms.h), on a
// rendered pair of a room with a box, the camera moving 2 cm, started near the truth as from an
// odometry prior: every large plane gets a term consistent with the true motion and counts as
// measured without a single keypoint, also on a one-level pyramid; with the weight at 0 nothing
// is attached and the keypoint-only statuses stay.
#include "slam/system/dense_plane_terms.h"

#include <gtest/gtest.h>

#include <utility>

#include "slam/segment/frame_segmenter.h"
#include "tests/motion/rendered_pair.h"

namespace tessera::system {
namespace {

using core::SE3;

struct Case {
  testing::RenderedPair pair;
  segment::FrameSegmentation prev, cur;
};

const Case& renderedCase() {
  static const Case c = [] {
    render::Renderer r;
    Case k;
    k.pair = testing::renderPair(
        r, SE3::exp((core::Vec6() << 0.015, -0.006, 0.012, 0.004, 0.010, -0.003).finished()));
    k.prev = segment::segmentFrame(k.pair.prev.bgr, k.pair.prev.depth, k.pair.K);
    k.cur = segment::segmentFrame(k.pair.cur.bgr, k.pair.cur.depth, k.pair.K);
    return k;
  }();
  return c;
}

// Observations without keypoints and without association: only the dense term can measure.
std::vector<motion::PlaneObservation> bareObservations(const Case& c,
                                                       const motion::PlaneMotionOptions& o) {
  motion::PlaneAssociation none;
  none.prev_of_cur.assign(c.cur.planes.size(), -1);
  none.jaccard.assign(c.cur.planes.size(), 0.0);
  return motion::buildPlaneObservations(c.prev, c.cur, {}, {}, {}, none, o);
}

// The two frames' pyramids.
std::pair<track::FramePyramid, track::FramePyramid> pyramids(const Case& c,
                                                             const track::TrackOptions& to) {
  return {track::FramePyramid::build(c.pair.prev.bgr, c.pair.prev.depth, c.pair.K, to),
          track::FramePyramid::build(c.pair.cur.bgr, c.pair.cur.depth, c.pair.K, to)};
}

void expectLargePlanesMeasured(int pyramid_levels) {
  const Case& c = renderedCase();
  track::TrackOptions to;
  to.pyramid_levels = pyramid_levels;
  const auto [prev, cur] = pyramids(c, to);
  const motion::PlaneMotionOptions o;
  std::vector<motion::PlaneObservation> obs = bareObservations(c, o);
  for (const auto& ob : obs) ASSERT_FALSE(ob.measured());
  // T_prev_cur of the static scene: current camera-frame points into the previous frame.
  const SE3 truth = c.pair.T_cur_prev().inverse();
  // Started where the pipeline starts: the odometry prior, here 3 mm and 0.1 deg off.
  const SE3 start =
      SE3::exp((core::Vec6() << 0.002, -0.002, 0.001, 0.0012, -0.0008, 0.0).finished()) * truth;
  attachDensePlaneTerms(obs, prev, cur, c.cur, start, o, to);
  int large = 0;
  for (std::size_t i = 0; i < obs.size(); ++i) {
    if (c.cur.planes[i].pixels < 20000) continue;
    ++large;
    ASSERT_TRUE(obs[i].dense.has_value()) << "plane " << i << ", " << pyramid_levels << " levels";
    EXPECT_TRUE(obs[i].measured()) << "plane " << i;
    // The truth is consistent with the term (chi-square, 6 dof, 99.9 %: 22.46); measured
    // 0.5-10.3. From 1 cm / 0.35 deg away it is not (up to 59; from 2 cm, 65-364): 3 steps per
    // level do not converge that far (docs/motion.md "Session 9").
    const double chi2 =
        (obs[i].dense->sqrt_information * motion::denseResidual(*obs[i].dense, truth))
            .squaredNorm();
    EXPECT_LT(chi2, 22.46) << "plane " << i << ", " << pyramid_levels << " levels";
  }
  EXPECT_GE(large, 2);
}

TEST(DensePlaneTerms, LargePlanesAreMeasuredWithoutKeypoints) { expectLargePlanesMeasured(5); }

TEST(DensePlaneTerms, APreviousPlanesMotionIsAStartWhenAskedFor) {
  // Started 2 cm / 0.7 deg from the truth the 3 steps per level leave terms inconsistent
  // with it; with dense_previous_start and each plane's previous motion at the truth (a plane
  // keeping its motion from the last frame pair) every large plane's term is consistent again.
  // Without the option the previous motions are ignored, to the bit.
  const Case& c = renderedCase();
  const track::TrackOptions to;
  // Named references, not a structured binding: the lambda below captures them (C++17).
  const auto frames = pyramids(c, to);
  const track::FramePyramid& prev = frames.first;
  const track::FramePyramid& cur = frames.second;
  const SE3 truth = c.pair.T_cur_prev().inverse();
  const SE3 far =
      SE3::exp((core::Vec6() << 0.015, -0.01, 0.005, 0.008, -0.008, 0.004).finished()) * truth;
  motion::PlaneMotionOptions o;
  auto attach = [&](const motion::PlaneMotionOptions& opt,
                    const std::vector<std::optional<SE3>>* previous) {
    std::vector<motion::PlaneObservation> obs = bareObservations(c, opt);
    for (std::size_t i = 0; i < obs.size(); ++i) obs[i].prev_plane = static_cast<int>(i);
    attachDensePlaneTerms(obs, prev, cur, c.cur, far, opt, to, previous);
    return obs;
  };
  const std::vector<std::optional<SE3>> previous(c.cur.planes.size(), truth);
  const std::vector<motion::PlaneObservation> plain = attach(o, nullptr);
  const std::vector<motion::PlaneObservation> ignored = attach(o, &previous);
  o.dense_previous_start = true;
  const std::vector<motion::PlaneObservation> used = attach(o, &previous);
  int large = 0, inconsistent_plain = 0;
  for (std::size_t i = 0; i < used.size(); ++i) {
    ASSERT_EQ(plain[i].dense.has_value(), ignored[i].dense.has_value());
    if (plain[i].dense) {
      EXPECT_TRUE(plain[i].dense->T.matrix() == ignored[i].dense->T.matrix()) << "plane " << i;
    }
    if (c.cur.planes[i].pixels < 20000) continue;
    ++large;
    ASSERT_TRUE(used[i].dense.has_value()) << "plane " << i;
    auto chi2 = [&](const motion::PlaneObservation& ob) {
      return (ob.dense->sqrt_information * motion::denseResidual(*ob.dense, truth)).squaredNorm();
    };
    EXPECT_LT(chi2(used[i]), 22.46) << "plane " << i;
    // From the far start two of the three large planes end inconsistent (chi-square 38 and
    // 46; the third 4.0), from the previous motion all three are consistent (0.2-13).
    inconsistent_plain += chi2(plain[i]) > 22.46 ? 1 : 0;
  }
  EXPECT_GE(large, 2);
  EXPECT_GE(inconsistent_plain, 1);
}

TEST(DensePlaneTerms, AOneLevelPyramidRunsOnTheLevelItHas) { expectLargePlanesMeasured(1); }

TEST(DensePlaneTerms, WeightZeroAttachesNothing) {
  const Case& c = renderedCase();
  const track::TrackOptions to;
  const auto [prev, cur] = pyramids(c, to);
  motion::PlaneMotionOptions o;
  o.dense_weight = 0.0;
  std::vector<motion::PlaneObservation> obs = bareObservations(c, o);
  attachDensePlaneTerms(obs, prev, cur, c.cur, SE3(), o, to);
  for (const auto& ob : obs) {
    EXPECT_FALSE(ob.dense.has_value());
    EXPECT_FALSE(ob.measured());
  }
}

}  // namespace
}  // namespace tessera::system
