#include "slam/motion/plane_observations.h"

#include <gtest/gtest.h>

#include "slam/core/error.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_motion_cost.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;

segment::Plane plane(const Vec3& n, double d, int pixels) {
  segment::Plane p;
  p.normal = n.normalized();
  p.d = d;
  p.pixels = pixels;
  return p;
}

// Two associated planes: the first keeps its extent (10000 -> 9800 px), the second shrinks by
// 30 % (10000 -> 7000 px), as a face does when something moves in front of it.
struct Pair {
  segment::FrameSegmentation prev, cur;
  PlaneAssociation assoc;
  Pair() {
    const Vec3 a(0, 0, -1), b(0.3, -1, -0.2);
    prev.planes = {plane(a, 2.0, 10000), plane(b, 1.5, 10000)};
    cur.planes = {plane(a, 2.0, 9800), plane(b, 1.5, 7000)};
    assoc.prev_of_cur = {0, 1};
    assoc.jaccard = {0.9, 0.7};
  }
  std::vector<PlaneObservation> observations(const PlaneMotionOptions& o) const {
    return buildPlaneObservations(prev, cur, FrameFeatures{}, FrameFeatures{}, {}, assoc, o);
  }
};

TEST(PlaneObservations, EveryPlaneTermHasWeightOneByDefault) {
  const std::vector<PlaneObservation> obs = Pair().observations(PlaneMotionOptions{});
  ASSERT_EQ(obs.size(), 2u);
  for (const PlaneObservation& o : obs) {
    ASSERT_TRUE(o.plane_term.has_value());
    EXPECT_EQ(o.plane_term->weight, 1.0);
  }
}

TEST(PlaneObservations, OnlyAPlaneThatKeptItsExtentGetsTheStableWeight) {
  PlaneMotionOptions opt;
  opt.stable_extent_lambda_h = 1e5;  // 10x lambda_h = 1e4
  const std::vector<PlaneObservation> obs = Pair().observations(opt);
  ASSERT_EQ(obs.size(), 2u);
  ASSERT_TRUE(obs[0].plane_term && obs[1].plane_term);
  EXPECT_DOUBLE_EQ(obs[0].plane_term->weight, 10.0);
  EXPECT_EQ(obs[1].plane_term->weight, 1.0);
  // The ratio is inclusive: 7000 / 10000 = 0.7 counts as stable at 0.7.
  opt.stable_extent_ratio = 0.7;
  EXPECT_DOUBLE_EQ(Pair().observations(opt)[1].plane_term->weight, 10.0);
}

TEST(PlaneObservations, TheStableWeightScalesThePlaneTermsCostAndInformation) {
  PlaneMotionOptions opt;
  const PlaneObservation loose = Pair().observations(opt)[0];
  opt.stable_extent_lambda_h = 1e5;
  const PlaneObservation tight = Pair().observations(opt)[0];
  // The first plane (n = -z, d = 2) seen after a 1 cm motion along its normal that the motion
  // does not explain: a plane term alone, so the cost is lambda_h |q|^2 with |q| = 1 cm.
  const SE3 T(core::Mat3::Identity(), Vec3(0, 0, 0.01));
  const double c_loose = planeCost(loose, T, opt);
  const double c_tight = planeCost(tight, T, opt);
  EXPECT_NEAR(c_loose, 1e4 * 0.01 * 0.01, 1e-9);
  EXPECT_NEAR(c_tight, 10.0 * c_loose, 1e-9);
  const core::Mat6 H_loose = motionHessian({{&loose, 1.0}}, SE3(), opt);
  const core::Mat6 H_tight = motionHessian({{&tight, 1.0}}, SE3(), opt);
  EXPECT_NEAR((H_tight - 10.0 * H_loose).norm(), 0.0, 1e-6 * H_tight.norm());
}

TEST(PlaneObservations, TheStableWeightReachesThePerPlaneSolve) {
  // The first plane moved 1 cm away along its normal (d 2.00 -> 2.01), no keypoints: the solve
  // balances the plane term against the weak identity prior (5 cm). The 1 cm offset left
  // unexplained is 1 cm / (1 + (sigma_prior / sigma_plane)^2): 1 / 26 of it with lambda_h 1e4
  // (sigma 1 cm), 1 / 251 with 1e5 (sigma 3.16 mm).
  Pair p;
  p.cur.planes[0].d = 2.01;
  PlaneMotionOptions opt;
  auto residualAfterSolve = [&](const PlaneMotionOptions& o) {
    const PlaneObservation obs = p.observations(o)[0];
    EXPECT_EQ(obs.status, PlaneMotionStatus::kPlanePrior);
    const PlaneMotion m = estimatePlaneMotions({obs}, o, SE3(), false)[0];
    return planeResidual(*obs.plane_term, m.own_T).norm();
  };
  EXPECT_NEAR(residualAfterSolve(opt), 0.01 / 26.0, 2e-5);
  opt.stable_extent_lambda_h = 1e5;
  EXPECT_NEAR(residualAfterSolve(opt), 0.01 / 251.0, 2e-6);
}

TEST(PlaneObservations, StableExtentOptionsAreValidated) {
  MultimotionOptions o;
  o.plane.stable_extent_lambda_h = -1;
  EXPECT_THROW(o.validate(), core::ParameterError);
  o = MultimotionOptions{};
  o.plane.stable_extent_ratio = 0.0;
  EXPECT_THROW(o.validate(), core::ParameterError);
  o.plane.stable_extent_ratio = 1.5;
  EXPECT_THROW(o.validate(), core::ParameterError);
  o.plane.stable_extent_ratio = 1.0;
  EXPECT_NO_THROW(o.validate());
}

}  // namespace
}  // namespace tessera::motion
