// The dense evidence of stage 3 (PlaneMotionOptions::dense_weight): the term's construction
// (scaling, floors), its residual, its Ceres cost (Jacobians against central differences), its
// place in e_i and the solve, and the status it gives a plane without keypoints.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>
#include <vector>

#include "slam/core/error.h"
#include "slam/motion/multimotion_options.h"
#include "slam/motion/plane_motion.h"
#include "slam/motion/plane_motion_cost.h"
#include "slam/motion/plane_observations.h"

namespace tessera::motion {
namespace {

using core::Mat6;
using core::SE3;
using core::Vec3;
using core::Vec6;

const SE3 kDense = SE3::exp((Vec6() << 0.012, -0.004, 0.007, 0.010, -0.020, 0.004).finished());

// A raw information as a segment's pixels give it: 0.2 mm / 0.01 deg standard deviations.
Mat6 rawInformation() {
  Vec6 s;
  s << 2e-4, 2e-4, 2e-4, 1.7e-4, 1.7e-4, 1.7e-4;
  return s.cwiseInverse().cwiseAbs2().asDiagonal();
}

TEST(DenseMotionTerm, OffAtWeightZero) {
  PlaneMotionOptions o;
  o.dense_weight = 0.0;
  EXPECT_FALSE(makeDenseMotionTerm(kDense, rawInformation(), o).has_value());
}

TEST(DenseMotionTerm, TheFloorsBoundWhatThePixelsMayClaim) {
  const PlaneMotionOptions o;  // floors 2 mm, 0.1 deg
  const auto t = makeDenseMotionTerm(kDense, rawInformation(), o);
  ASSERT_TRUE(t.has_value());
  const Mat6& cov = t->covariance;
  const double sr = 0.1 * M_PI / 180.0;
  for (int k = 0; k < 3; ++k) {
    // Floor squared plus the raw (weight 1) variance; the 1 m regulariser is negligible.
    EXPECT_NEAR(cov(k, k), 0.002 * 0.002 + 4e-8, 1e-10);
    EXPECT_NEAR(cov(k + 3, k + 3), sr * sr + 1.7e-4 * 1.7e-4, 1e-10);
  }
  const Mat6 information = t->sqrt_information.transpose() * t->sqrt_information;
  EXPECT_LT((information * cov - Mat6::Identity()).norm(), 1e-9);
}

TEST(DenseMotionTerm, ResidualIsZeroAtItsMotionAndTheCostIsItsQuadraticForm) {
  const auto t = makeDenseMotionTerm(kDense, rawInformation(), PlaneMotionOptions{});
  ASSERT_TRUE(t.has_value());
  EXPECT_LT(denseResidual(*t, kDense).norm(), 1e-15);
  PlaneObservation o;
  o.dense = t;
  const Vec6 d = (Vec6() << 0.001, -0.002, 0.0005, 0.0003, 0.0, -0.0004).finished();
  const SE3 T = SE3::exp(d) * kDense;
  const Vec6 r = denseResidual(*t, T);
  // Against the covariance directly: the square root is the right one.
  EXPECT_NEAR(planeCost(o, T, PlaneMotionOptions{}), r.dot(t->covariance.ldlt().solve(r)),
              1e-9 * planeCost(o, T, PlaneMotionOptions{}));
  // First order: the residual is the left perturbation itself.
  EXPECT_LT((r - d).norm(), 1e-5);
}

TEST(DenseMotionTerm, CeresJacobiansMatchCentralDifferences) {
  const auto t = makeDenseMotionTerm(kDense, rawInformation(), PlaneMotionOptions{});
  ASSERT_TRUE(t.has_value());
  const core::Mat3 R0 = kDense.rotation();
  const DenseMotionCost f(*t, 0.7, R0);
  double w[3] = {0.003, -0.002, 0.001}, tr[3] = {0.011, -0.003, 0.008};
  double* params[2] = {w, tr};
  Eigen::Matrix<double, 6, 3, Eigen::RowMajor> Jw, Jt;
  double* jac[2] = {Jw.data(), Jt.data()};
  Vec6 r0;
  ASSERT_TRUE(f.Evaluate(params, r0.data(), jac));
  const double h = 1e-7;
  for (int b = 0; b < 2; ++b) {
    for (int k = 0; k < 3; ++k) {
      double* p = params[b];
      const double keep = p[k];
      Vec6 rp, rm;
      p[k] = keep + h;
      f.Evaluate(params, rp.data(), nullptr);
      p[k] = keep - h;
      f.Evaluate(params, rm.data(), nullptr);
      p[k] = keep;
      const Vec6 numeric = (rp - rm) / (2 * h);
      const Vec6 analytic = b == 0 ? Vec6(Jw.col(k)) : Vec6(Jt.col(k));
      // The rotation part is first order in the residual (a few mrad here): 1 % of its scale.
      EXPECT_LT((numeric - analytic).norm(), 0.01 * numeric.norm() + 1e-6) << b << " " << k;
    }
  }
}

TEST(DenseMotionTerm, AloneItFixesTheSolveAndMeasuresAPlaneWithoutKeypoints) {
  const PlaneMotionOptions opt;
  PlaneObservation o;
  o.dense = makeDenseMotionTerm(kDense, rawInformation(), opt);
  ASSERT_TRUE(o.dense.has_value());
  EXPECT_EQ(classifyObservation(o, opt), PlaneMotionStatus::kMeasured);
  const MotionSolve s = solveMotion({{&o, 1.0}}, SE3(), nullptr, opt);
  EXPECT_LT((s.T.translation() - kDense.translation()).norm(), 1e-6);
  EXPECT_LT(core::logSO3(s.T.rotation() * kDense.rotation().transpose()).norm(), 1e-6);
  // A term that leaves translation to the 1 m regulariser does not measure the plane.
  Mat6 weak = rawInformation();
  weak.topLeftCorner<3, 3>().setZero();
  o.dense = makeDenseMotionTerm(kDense, weak, opt);
  ASSERT_TRUE(o.dense.has_value());
  EXPECT_EQ(classifyObservation(o, opt), PlaneMotionStatus::kUnknown);
}

TEST(DenseMotionTerm, OptionsAreValidated) {
  // Each edit makes the default options invalid.
  const std::vector<std::function<void(PlaneMotionOptions&)>> edits = {
      [](PlaneMotionOptions& p) { p.dense_weight = -1; },
      [](PlaneMotionOptions& p) { p.dense_sigma_floor_translation = 0; },
      [](PlaneMotionOptions& p) { p.dense_sigma_floor_rotation_deg = -0.1; },
      [](PlaneMotionOptions& p) { p.dense_measured_sigma = 0; },
      [](PlaneMotionOptions& p) { p.dense_coarsest_iterations = 0; },
      [](PlaneMotionOptions& p) { p.dense_iterations = 0; }};
  for (const auto& edit : edits) {
    MultimotionOptions o;
    edit(o.plane);
    EXPECT_THROW(o.validate(), core::ParameterError);
  }
}

}  // namespace
}  // namespace tessera::motion
