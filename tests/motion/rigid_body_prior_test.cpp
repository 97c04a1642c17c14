#include "slam/motion/rigid_body_prior.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "tests/motion/synthetic_planes.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;
using testing::motionOf;
using testing::Patch;
using testing::rotationErrorDeg;
using testing::syntheticObservation;
using testing::translationError;

// Two faces of a 0.8 m box at 2 m.
std::vector<PlaneObservation> boxFaces(const SE3& T, int keypoints, double outliers,
                                       std::mt19937& rng) {
  Patch front, side;
  front.centre = Vec3(0, 0, 2);
  front.half_u = front.half_v = 0.4;
  side.centre = Vec3(0.4, 0, 2.4);
  side.axis_u = Vec3(0, 0, 1);
  side.half_u = side.half_v = 0.4;
  testing::SyntheticOptions o;
  o.keypoints = keypoints;
  o.outlier_fraction = outliers;
  return {syntheticObservation(front, T, 0, o, rng), syntheticObservation(side, T, 1, o, rng)};
}

std::vector<const PlaneObservation*> pointers(const std::vector<PlaneObservation>& v) {
  std::vector<const PlaneObservation*> p;
  for (const auto& o : v) p.push_back(&o);
  return p;
}

TEST(RigidBodyPrior, RansacWithHalfOutliersRecoversAKnownMotion) {
  std::mt19937 rng(21);
  const SE3 T = motionOf(0.04, -0.01, 0.03, 1.0, -2.0, 0.5);
  const std::vector<PlaneObservation> faces = boxFaces(T, 100, 0.5, rng);
  const RigidBodyPriorOptions opt;
  const RigidBodyPrior p = estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}),
                                                  bodySeed(opt.seed, 0), opt, {});
  EXPECT_TRUE(p.reliable);
  EXPECT_EQ(p.keypoints, 200);
  // 100 true inliers; a few outliers land within the gate by chance.
  EXPECT_GE(p.inliers, 95);
  EXPECT_LE(p.inliers, 110);
  EXPECT_NEAR(p.inlier_ratio, p.inliers / 200.0, 1e-12);
  EXPECT_LT(translationError(p.T, T), 0.005);
  EXPECT_LT(rotationErrorDeg(p.T, T), 0.5);
  // 50 % inliers: the adaptive count is log(0.001) / log(1 - 0.125) = 52 plus the samples
  // before the best one was found; far below the cap.
  EXPECT_LT(p.iterations, 150);
  // The covariance is positive definite and explains the error (chi-square 6 dof, 99.9 %).
  const Eigen::SelfAdjointEigenSolver<core::Mat6> es(p.covariance);
  EXPECT_GT(es.eigenvalues().minCoeff(), 0.0);
  const core::Vec6 e = (T * p.T.inverse()).log();
  EXPECT_LT(e.dot(p.covariance.inverse() * e), 22.5);
  EXPECT_LT(std::sqrt(p.covariance(0, 0)), 0.01);  // mm-level, not the 1e6 of "unknown"
}

TEST(RigidBodyPrior, DeterministicForASeedAndRobustToIt) {
  std::mt19937 rng(22);
  const SE3 T = motionOf(-0.02, 0.01, 0.05, 0.0, 3.0, 0.0);
  const std::vector<PlaneObservation> faces = boxFaces(T, 60, 0.3, rng);
  const RigidBodyPriorOptions opt;
  const RigidBodyPrior a =
      estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}), 7, opt, {});
  const RigidBodyPrior b =
      estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}), 7, opt, {});
  EXPECT_EQ(a.T.matrix(), b.T.matrix());
  EXPECT_EQ(a.covariance, b.covariance);
  EXPECT_EQ(a.iterations, b.iterations);
  for (std::uint64_t seed = 1; seed < 6; ++seed) {
    const RigidBodyPrior c = estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}),
                                                    bodySeed(seed, 3), opt, {});
    EXPECT_LT(translationError(c.T, a.T), 1e-3) << seed;
    EXPECT_LT(rotationErrorDeg(c.T, a.T), 0.05) << seed;
  }
  EXPECT_NE(bodySeed(1, 0), bodySeed(1, 1));
  EXPECT_NE(bodySeed(1, 0), bodySeed(2, 0));
}

TEST(RigidBodyPrior, TooFewMatchesIsUnreliableWithAPriorFilledCovariance) {
  std::mt19937 rng(23);
  const SE3 T = motionOf(0.02, 0.0, 0.01, 0, 0, 0);
  const std::vector<PlaneObservation> faces = boxFaces(T, 1, 0.0, rng);  // 2 matches in all
  const RigidBodyPriorOptions opt;
  const RigidBodyPrior p =
      estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}), 1, opt, {});
  EXPECT_FALSE(p.reliable);
  EXPECT_EQ(p.keypoints, 2);
  EXPECT_TRUE(p.T.isValid());
  // Two perpendicular plane terms and two matches still give a usable motion ...
  EXPECT_LT(translationError(p.T, T), 0.01);
  // ... and a finite covariance no larger than the prior's.
  for (int i = 0; i < 3; ++i) EXPECT_LE(std::sqrt(p.covariance(i, i)), 0.05 + 1e-9);
}

TEST(RigidBodyPrior, DenseRefinementUsesThePlanesDenseTermsAndLeavesThePriorAlone) {
  // 12 matches per face (noisy at 2-2.4 m) and a dense term per face at the true motion: the
  // dense-refined motion is nearer the truth than the keypoint prior, which is the same to the
  // bit with and without the refinement (stage 5 reads T). Unreliable bodies, bodies without
  // dense terms and the option off give no dense_T.
  std::mt19937 rng(31);
  const SE3 T = motionOf(0.03, 0.01, -0.02, 0.8, -0.5, 0.3);
  std::vector<PlaneObservation> faces = boxFaces(T, 12, 0.0, rng);
  const RigidBodyPriorOptions opt;
  const RigidBodyPrior bare = estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}),
                                                     bodySeed(opt.seed, 0), opt, {});
  ASSERT_TRUE(bare.reliable);
  EXPECT_FALSE(bare.dense_T.has_value());  // no plane has a dense term

  const PlaneMotionOptions popt;
  for (PlaneObservation& f : faces) {
    f.dense = makeDenseMotionTerm(T, 1e8 * core::Mat6::Identity(), popt);
  }
  const RigidBodyPrior p = estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}),
                                                  bodySeed(opt.seed, 0), opt, {});
  ASSERT_TRUE(p.dense_T.has_value());
  EXPECT_TRUE(p.T.matrix() == bare.T.matrix());
  EXPECT_TRUE(p.covariance == bare.covariance);
  EXPECT_LT(translationError(*p.dense_T, T), 0.5 * translationError(p.T, T));
  EXPECT_LT(translationError(*p.dense_T, T), 0.003);  // within the 2 mm floor's reach

  RigidBodyPriorOptions off = opt;
  off.dense_refinement = false;
  EXPECT_FALSE(estimateRigidBodyPrior(pointers(faces), SE3(), weakMotionPrior({}),
                                      bodySeed(opt.seed, 0), off, {})
                   .dense_T.has_value());
  std::vector<PlaneObservation> few = boxFaces(T, 1, 0.0, rng);
  for (PlaneObservation& f : few) f.dense = faces[0].dense;
  const RigidBodyPrior u =
      estimateRigidBodyPrior(pointers(few), SE3(), weakMotionPrior({}), 1, opt, {});
  EXPECT_FALSE(u.reliable);
  EXPECT_FALSE(u.dense_T.has_value());
}

}  // namespace
}  // namespace tessera::motion
