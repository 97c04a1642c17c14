#include "slam/motion/plane_motion.h"

#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>

#include "slam/core/error.h"
#include "slam/motion/plane_motion_cost.h"
#include "slam/motion/rigid_fit.h"
#include "tests/motion/synthetic_planes.h"

namespace tessera::motion {
namespace {

using core::Mat3;
using core::SE3;
using core::Vec3;
using testing::motionOf;
using testing::Patch;
using testing::rotationErrorDeg;
using testing::syntheticObservation;
using testing::translationError;

// Central differences of a cost function's residuals with respect to both parameter blocks.
void expectJacobiansMatch(const ceres::CostFunction& f, const double* w, const double* t,
                          double tol) {
  const int n = f.num_residuals();
  std::vector<double> r(n), Jw(3 * n), Jt(3 * n);
  const double* params[2] = {w, t};
  double* jac[2] = {Jw.data(), Jt.data()};
  ASSERT_TRUE(f.Evaluate(params, r.data(), jac));
  for (int block = 0; block < 2; ++block) {
    for (int c = 0; c < 3; ++c) {
      double p[2][3] = {{w[0], w[1], w[2]}, {t[0], t[1], t[2]}};
      const double h = 1e-6;
      std::vector<double> rp(n), rm(n);
      p[block][c] += h;
      const double* pp[2] = {p[0], p[1]};
      f.Evaluate(pp, rp.data(), nullptr);
      p[block][c] -= 2 * h;
      f.Evaluate(pp, rm.data(), nullptr);
      for (int i = 0; i < n; ++i) {
        const double numeric = (rp[i] - rm[i]) / (2 * h);
        const double analytic = (block == 0 ? Jw : Jt)[3 * i + c];
        EXPECT_NEAR(analytic, numeric, tol * (1.0 + std::abs(numeric)))
            << "block " << block << " column " << c << " residual " << i;
      }
    }
  }
}

TEST(PlaneMotionCost, KeypointJacobiansMatchFiniteDifferencesInAndBeyondHuber) {
  std::mt19937 rng(1);
  testing::SyntheticOptions so;
  so.keypoints = 30;
  so.outlier_fraction = 0.3;  // residuals beyond the Huber threshold as well
  const PlaneObservation o =
      syntheticObservation(Patch{}, motionOf(0.02, 0, 0.01, 0, 2, 0), 0, so, rng);
  const Mat3 R0 = core::expSO3(Vec3(0.01, -0.02, 0.03));
  const KeypointsCost f(o.pairs.data(), static_cast<int>(o.pairs.size()), 0.7, 2.796, R0);
  const double w[3] = {0.02, -0.01, 0.015}, t[3] = {0.01, 0.02, -0.03};
  expectJacobiansMatch(f, w, t, 1e-5);
}

TEST(PlaneMotionCost, PlaneJacobiansMatchFiniteDifferencesAlsoForAFloor) {
  // A frontal plane and a floor seen by a forward camera (n_z = 0: the paper's atan(n_y / n_z)
  // is singular there, the chart form is not).
  for (const Vec3& n : {Vec3(0.1, 0.2, -1).normalized(), Vec3(0, -1, 0)}) {
    const PlaneTerm term = makePlaneTerm(n, 1.3, core::expSO3(Vec3(0.01, 0.02, 0)) * n, 1.31);
    const PlaneTermCost f(term, 1e4, core::expSO3(Vec3(0.0, 0.01, -0.02)));
    const double w[3] = {0.01, 0.005, -0.02}, t[3] = {0.02, -0.01, 0.03};
    expectJacobiansMatch(f, w, t, 1e-5);
    const Vec3 r = planeResidual(term, SE3());
    EXPECT_TRUE(r.allFinite());
  }
}

TEST(PlaneMotionCost, PlaneTermIsZeroAtTheTrueMotionAndEqualsThePapersQForFrontalPlanes) {
  const Vec3 n = Vec3(0.05, -0.1, -1).normalized();
  const double d = 2.0;
  const SE3 T = motionOf(0.03, -0.02, 0.05, 1, -2, 0.5);
  // Previous plane: the current one moved into the previous frame (x_prev = T x_cur).
  const Vec3 n_prev = T.rotation() * n;
  const double d_prev = d - n_prev.dot(T.translation());
  const PlaneTerm term = makePlaneTerm(n, d, n_prev, d_prev);
  EXPECT_LT(planeResidual(term, T).norm(), 1e-12);
  EXPECT_GT(planeResidual(term, SE3()).norm(), 0.01);  // the motion is visible in q
  // For a frontal plane the chart is the camera frame and the residual is the paper's
  // q(Pi_i) - q(Pi_i') with q(Pi) = [atan(nx/nz), atan(ny/nz), d], up to the sign of the two
  // angles (atan(nx / nz) = -atan2(nx, -nz) for nz < 0).
  const PlaneTerm frontal = makePlaneTerm(-Vec3::UnitZ(), d, n_prev, d_prev);
  EXPECT_TRUE(frontal.chart.isApprox(Mat3::Identity(), 1e-12));
  auto q = [](const Vec3& m, double dd) {
    return Vec3(std::atan(m.x() / m.z()), std::atan(m.y() / m.z()), dd);
  };
  const Vec3 paper = q(-Vec3::UnitZ(), d) - q(n_prev, d_prev);
  const Vec3 ours = planeResidual(frontal, SE3());
  EXPECT_NEAR(ours.x(), -paper.x(), 1e-12);
  EXPECT_NEAR(ours.y(), -paper.y(), 1e-12);
  EXPECT_NEAR(ours.z(), paper.z(), 1e-12);
}

TEST(PlaneMotion, RecoversTheMotionOfOneTexturedPlane) {
  std::mt19937 rng(2);
  const SE3 T = motionOf(0.03, -0.01, 0.02, 0.5, -1.5, 0.8);
  const PlaneObservation o = syntheticObservation(Patch{}, T, 0, {}, rng);
  ASSERT_EQ(o.status, PlaneMotionStatus::kMeasured);
  const PlaneMotionOptions opt;
  const MotionSolve s = solveMotion({{&o, 1.0}}, SE3(), nullptr, opt);
  EXPECT_TRUE(s.converged);
  // A 0.6 m patch at 2 m fixes its own points well but the rotation only to ~0.5 deg (lever arm
  // 0.17 m), which moves the translation at the camera centre by 2 m x 0.5 deg = 2 cm. So check
  // the transfer of the patch's points, and the error against the predicted covariance.
  EXPECT_LT((s.T * Vec3(0, 0, 2) - T * Vec3(0, 0, 2)).norm(), 0.005);  // ~3 sigma
  for (const Vec3& x : {Vec3(0.3, 0.3, 2), Vec3(-0.3, 0.3, 2), Vec3(0.3, -0.3, 2)}) {
    EXPECT_LT((s.T * x - T * x).norm(), 0.012);
  }
  const core::Vec6 e = (T * s.T.inverse()).log();
  const core::Mat6 H = motionHessian({{&o, 1.0}}, s.T, opt);
  EXPECT_LT(e.dot(H * e), 22.5);  // chi-square 6 dof, 99.9 %
  // A minimum: the cost grows in every direction.
  for (int k = 0; k < 6; ++k) {
    core::Vec6 xi = core::Vec6::Zero();
    xi(k) = 1e-3;
    EXPECT_GT(planeCost(o, SE3::exp(xi) * s.T, opt), s.cost);
    EXPECT_GT(planeCost(o, SE3::exp(-xi) * s.T, opt), s.cost);
  }
}

TEST(PlaneMotion, HessianInverseMatchesTheScatterOfTheEstimates) {
  // Monte Carlo: the predicted covariance of the left twist error must match the empirical one.
  const SE3 T = motionOf(0.02, 0.01, -0.01, 0.3, 1.0, -0.4);
  const PlaneMotionOptions opt;
  core::Mat6 empirical = core::Mat6::Zero(), predicted = core::Mat6::Zero();
  const int trials = 150;
  std::mt19937 rng(3);
  for (int k = 0; k < trials; ++k) {
    testing::SyntheticOptions so;
    so.plane_term = false;
    const PlaneObservation o = syntheticObservation(Patch{}, T, 0, so, rng);
    const MotionSolve s = solveMotion({{&o, 1.0}}, SE3(), nullptr, opt);
    const core::Vec6 e = (T * s.T.inverse()).log();  // T = exp(e) T_est
    empirical += e * e.transpose() / trials;
    predicted += motionHessian({{&o, 1.0}}, s.T, opt).inverse() / trials;
  }
  for (int i = 0; i < 6; ++i) {
    EXPECT_NEAR(std::sqrt(empirical(i, i)), std::sqrt(predicted(i, i)),
                0.2 * std::sqrt(predicted(i, i)))
        << "component " << i;
  }
}

TEST(PlaneMotion, TooFewMatchesFallBackToThePlaneTermAndThePrior) {
  std::mt19937 rng(4);
  const SE3 T = motionOf(0.02, 0.015, 0.03, 1.0, -0.5, 0.0);
  testing::SyntheticOptions so;
  so.keypoints = 2;
  so.noise_scale = 0.0;
  const PlaneObservation o = syntheticObservation(Patch{}, T, 0, so, rng);
  ASSERT_EQ(o.status, PlaneMotionStatus::kPlanePrior);
  const std::vector<PlaneMotion> m = estimatePlaneMotions({o}, {});
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].status, PlaneMotionStatus::kPlanePrior);
  // The plane term is satisfied ...
  EXPECT_LT(planeResidual(*o.plane_term, m[0].T).norm(), 5e-3);
  // ... and with 2 exact matches plus the plane the motion is in fact determined.
  EXPECT_LT(translationError(m[0].T, T), 0.005);

  // Without keypoints the in-plane translation comes from the prior (identity): the plane at
  // z = 2 facing the camera sees only the z component of the motion.
  PlaneObservation bare = o;
  bare.pairs.clear();
  bare.status = classifyObservation(bare, {});
  const PlaneMotion p = estimatePlaneMotions({bare}, {})[0];
  EXPECT_NEAR(p.T.translation().z(), T.translation().z(), 2e-3);
  EXPECT_NEAR(p.T.translation().x(), 0.0, 0.01);
  EXPECT_NEAR(p.T.translation().y(), 0.0, 0.01);
  // With a camera motion prior it is that prior instead.
  const SE3 prior = motionOf(0.01, -0.02, 0.0, 0, 0, 0);
  const PlaneMotion q = estimatePlaneMotions({bare}, {}, prior)[0];
  EXPECT_NEAR(q.T.translation().x(), 0.01, 0.005);
  EXPECT_NEAR(q.T.translation().y(), -0.02, 0.005);
}

TEST(PlaneMotion, CollinearKeypointsAreDegenerate) {
  PlaneObservation o;
  for (int k = 0; k < 10; ++k) {
    const Vec3 x(0.05 * k, 0.0, 2.0);
    o.pairs.push_back(makeKeypointPair(x, Mat3::Identity() * 1e-5, x, Mat3::Identity() * 1e-5));
  }
  EXPECT_EQ(classifyObservation(o, {}), PlaneMotionStatus::kUnknown);
  o.plane_term = makePlaneTerm(-Vec3::UnitZ(), 2.0, -Vec3::UnitZ(), 2.0);
  EXPECT_EQ(classifyObservation(o, {}), PlaneMotionStatus::kPlanePrior);
  o.pairs.push_back(makeKeypointPair(Vec3(0, 0.1, 2), Mat3::Identity() * 1e-5, Vec3(0, 0.1, 2),
                                     Mat3::Identity() * 1e-5));
  EXPECT_EQ(classifyObservation(o, {}), PlaneMotionStatus::kMeasured);
}

TEST(PlaneMotion, NoDataGivesThePriorUnchanged) {
  PlaneObservation o;
  o.status = PlaneMotionStatus::kUnknown;
  const SE3 prior = motionOf(0.01, 0.02, 0.03, 1, 2, 3);
  const PlaneMotion m = estimatePlaneMotions({o}, {}, prior)[0];
  EXPECT_EQ(m.status, PlaneMotionStatus::kUnknown);
  EXPECT_LT(translationError(m.T, prior), 1e-9);
  EXPECT_LT(rotationErrorDeg(m.T, prior), 1e-6);
  EXPECT_EQ(m.own_cost, 0.0);
}

TEST(RigidFit, RecoversExactMotionsAndRejectsCollinearPoints) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int trial = 0; trial < 20; ++trial) {
    const SE3 T = SE3::exp(
        (core::Vec6() << u(rng), u(rng), u(rng), 2 * u(rng), 2 * u(rng), 2 * u(rng)).finished());
    std::vector<Vec3> cur, prev;
    std::vector<double> w;
    for (int k = 0; k < 3 + trial; ++k) {
      cur.emplace_back(u(rng), u(rng), 2 + u(rng));
      prev.push_back(T * cur.back());
      w.push_back(0.5 + 0.5 * (u(rng) + 1));
    }
    for (const double* weights :
         {static_cast<const double*>(nullptr), static_cast<const double*>(w.data())}) {
      const auto fit =
          fitRigidTransform(cur.data(), prev.data(), static_cast<int>(cur.size()), weights);
      ASSERT_TRUE(fit);
      EXPECT_LT(translationError(*fit, T), 1e-9);
      EXPECT_LT(rotationErrorDeg(*fit, T), 1e-7);
    }
  }
  const std::vector<Vec3> line{{0, 0, 1}, {0.1, 0, 1}, {0.2, 0, 1}, {0.3, 0, 1}};
  EXPECT_FALSE(fitRigidTransform(line.data(), line.data(), 4));
  EXPECT_FALSE(fitRigidTransform(line.data(), line.data(), 2));
}

}  // namespace
}  // namespace tessera::motion
