#include "datasets/drifting_prior.h"

#include <gtest/gtest.h>

#include <cmath>

#include "datasets/tum_trajectory.h"
#include "eval/rpe.h"
#include "slam/core/error.h"
#include "tests/testing/test_data.h"

namespace tessera::datasets {
namespace {

using core::SE3;
using core::Vec3;

// A robot-like camera path: 0.3 m/s forward with slow turns, camera 1 m above the floor.
core::Trajectory robotPath(double seconds, double hz) {
  core::Trajectory t;
  double x = 0, y = 0, yaw = 0;
  const double dt = 1.0 / hz;
  for (int i = 0; i * dt <= seconds; ++i) {
    const double s = i * dt;
    yaw += 0.3 * std::sin(0.2 * s) * dt;
    x += 0.3 * std::cos(yaw) * dt;
    y += 0.3 * std::sin(yaw) * dt;
    // Camera optical axis (z) along the robot heading, y down.
    core::Mat3 R;
    R.col(2) = Vec3(std::cos(yaw), std::sin(yaw), 0);
    R.col(1) = Vec3(0, 0, -1);
    R.col(0) = R.col(1).cross(R.col(2));
    t.push_back(1000.0 + s, SE3(R, Vec3(x, y, 1.0)));
  }
  return t;
}

TEST(DriftingPrior, HitsRequestedDriftWithinTenPercent) {
  const core::Trajectory gt = robotPath(40.0, 30.0);
  for (double drift : {0.01, 0.07, 0.15, 0.30}) {
    DriftOptions opt;
    opt.drift_trans = drift;
    const DriftingPrior p = makeDriftingPrior(gt, opt);
    ASSERT_TRUE(p.calibrated);
    const eval::RpeResult rpe = eval::computeRpe(gt, p.prior);  // TUM rule, 1 s
    EXPECT_NEAR(rpe.trans.rmse, drift, 0.1 * drift) << drift;
    EXPECT_NEAR(rpe.rot.rmse * M_PI / 180.0, kDefaultRotPerTrans * drift,
                0.1 * kDefaultRotPerTrans * drift) << drift;
    EXPECT_DOUBLE_EQ(p.rpe_trans, rpe.trans.rmse);
  }
}

TEST(DriftingPrior, ExplicitRotationDrift) {
  const core::Trajectory gt = robotPath(30.0, 30.0);
  DriftOptions opt;
  opt.drift_trans = 0.05;
  opt.drift_rot = 0.02;
  const DriftingPrior p = makeDriftingPrior(gt, opt);
  const eval::RpeResult rpe = eval::computeRpe(gt, p.prior);
  EXPECT_NEAR(rpe.rot.rmse * M_PI / 180.0, 0.02, 0.002);
  EXPECT_NEAR(rpe.trans.rmse, 0.05, 0.005);
}

TEST(DriftingPrior, NominalScaleIsAlreadyClose) {
  // Without calibration the noise is normalised to about the requested drift per second.
  const core::Trajectory gt = robotPath(60.0, 30.0);
  DriftOptions opt;
  opt.calibration_iterations = 0;
  const DriftingPrior p = makeDriftingPrior(gt, opt);
  EXPECT_NEAR(p.rpe_trans, 0.07, 0.5 * 0.07);
}

TEST(DriftingPrior, DriftAccumulatesAndStartsAtGroundTruth) {
  const core::Trajectory gt = robotPath(30.0, 30.0);
  const DriftingPrior p = makeDriftingPrior(gt);
  ASSERT_EQ(p.prior.size(), gt.size());
  EXPECT_EQ(p.prior[0].pose.matrix(), gt[0].pose.matrix());
  EXPECT_EQ(p.prior.stamps(), gt.stamps());
  // Absolute error grows with time (odometry, not independent per-frame noise).
  const double e_early = (p.prior[30].pose.translation() - gt[30].pose.translation()).norm();
  const double e_late = (p.prior.back().pose.translation() - gt.back().pose.translation()).norm();
  EXPECT_GT(e_late, e_early);
  EXPECT_GT(e_late, 0.2);  // ~7 cm/s over 30 s
}

TEST(DriftingPrior, ZeroDriftIsGroundTruthAndSeedsAreDeterministic) {
  const core::Trajectory gt = robotPath(10.0, 30.0);
  DriftOptions zero;
  zero.drift_trans = 0.0;
  zero.drift_rot = 0.0;
  const DriftingPrior z = makeDriftingPrior(gt, zero);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_LT((z.prior[i].pose.matrix() - gt[i].pose.matrix()).norm(), 1e-9);
  }
  const DriftingPrior a = makeDriftingPrior(gt), b = makeDriftingPrior(gt);
  EXPECT_EQ(formatTumTrajectory(a.prior), formatTumTrajectory(b.prior));
  DriftOptions other;
  other.seed = 2;
  EXPECT_NE(formatTumTrajectory(makeDriftingPrior(gt, other).prior), formatTumTrajectory(a.prior));
}

TEST(DriftingPrior, ShortTrajectoryIsUncalibratedButValid) {
  const core::Trajectory gt = robotPath(0.5, 30.0);
  const DriftingPrior p = makeDriftingPrior(gt);
  EXPECT_FALSE(p.calibrated);
  EXPECT_EQ(p.prior.size(), gt.size());
}

TEST(DriftingPrior, RejectsNegativeDrift) {
  DriftOptions opt;
  opt.drift_trans = -0.1;
  EXPECT_THROW(makeDriftingPrior(robotPath(2.0, 30.0), opt), core::ParameterError);
}

TEST(DriftingPrior, RealGroundTruthAt100Hz) {
  TESSERA_REQUIRE_DATA(path, "tum-fr1-desk-9/groundtruth.txt");
  const core::Trajectory gt = readTumTrajectory(path);
  DriftOptions opt;
  opt.drift_trans = 0.07;
  const DriftingPrior p = makeDriftingPrior(gt, opt);
  EXPECT_NEAR(eval::computeRpe(gt, p.prior).trans.rmse, 0.07, 0.007);
}

}  // namespace
}  // namespace tessera::datasets
