// Properties of ATE / RPE on generated trajectories.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "eval/ate.h"
#include "eval/rpe.h"
#include "slam/core/error.h"

namespace tessera::eval {
namespace {

using core::SE3;
using core::Trajectory;
using core::Vec3;
using core::Vec6;

// A smooth wiggly 3D path at 30 Hz with changing orientation.
Trajectory makePath(int n, double dt = 1.0 / 30.0, double t0 = 100.0) {
  Trajectory t;
  for (int i = 0; i < n; ++i) {
    const double s = i * dt;
    Vec6 xi;
    xi << std::sin(s), 0.3 * std::cos(0.7 * s), 0.1 * s, 0.2 * std::sin(0.5 * s), 0.4 * s,
        0.05 * std::cos(s);
    t.push_back(t0 + s, SE3(SE3::exp(xi).rotation(), xi.head<3>()));
  }
  return t;
}

Trajectory perturb(const Trajectory& t, double sigma, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, sigma);
  Trajectory out;
  for (const auto& p : t) {
    Vec6 d;
    d << n(rng), n(rng), n(rng), n(rng), n(rng), n(rng);
    out.push_back(p.stamp, SE3::exp(d) * p.pose);
  }
  return out;
}

TEST(Ate, RigidlyMovedEstimateGivesZero) {
  const Trajectory gt = makePath(300);
  const SE3 M = SE3::exp((Vec6() << 5, -2, 1, 0.3, -1.0, 2.0).finished());
  const AteResult r = computeAte(gt, gt.transformed(M));
  EXPECT_EQ(r.stats.count, 300u);
  EXPECT_LT(r.stats.rmse, 1e-9);
  // Without alignment, the offset is the error.
  AteOptions none;
  none.align = AlignMode::kNone;
  EXPECT_GT(computeAte(gt, gt.transformed(M), none).stats.rmse, 1.0);
}

TEST(Ate, Sim3RecoversScale) {
  const Trajectory gt = makePath(200);
  Trajectory est;
  for (const auto& p : gt) est.push_back(p.stamp, SE3(p.pose.rotation(), 0.5 * p.pose.translation()));
  AteOptions opt;
  opt.align = AlignMode::kSim3;
  const AteResult r = computeAte(gt, est, opt);
  EXPECT_NEAR(r.alignment.scale, 2.0, 1e-9);
  EXPECT_LT(r.stats.rmse, 1e-9);
  // --scale 2 gives the same with a rigid alignment.
  AteOptions scaled;
  scaled.scale = 2.0;
  EXPECT_LT(computeAte(gt, est, scaled).stats.rmse, 1e-9);
}

TEST(Ate, ConstantOffsetWithoutAlignment) {
  const Trajectory gt = makePath(50);
  const Trajectory est = gt.transformed(SE3(core::Mat3::Identity(), Vec3(0.03, 0.04, 0.0)));
  AteOptions opt;
  opt.align = AlignMode::kNone;
  const AteResult r = computeAte(gt, est, opt);
  EXPECT_NEAR(r.stats.rmse, 0.05, 1e-12);
  EXPECT_NEAR(r.stats.std, 0.0, 1e-12);
  EXPECT_NEAR(r.stats.min, 0.05, 1e-12);
}

TEST(Ate, OffsetAndMaxDifferenceAssociation) {
  const Trajectory gt = makePath(100);
  Trajectory shifted;
  for (const auto& p : gt) shifted.push_back(p.stamp - 10.0, p.pose);
  EXPECT_THROW(computeAte(gt, shifted), core::ComputeError);
  AteOptions opt;
  opt.offset = 10.0;
  const AteResult r = computeAte(gt, shifted, opt);
  EXPECT_EQ(r.stats.count, 100u);
  EXPECT_LT(r.stats.rmse, 1e-9);
}

TEST(Ate, AlignedTrajectoryMatchesGroundTruth) {
  const Trajectory gt = makePath(80);
  const SE3 M = SE3::exp((Vec6() << 1, 2, 3, 0.1, 0.2, 0.3).finished());
  const AteResult r = computeAte(gt, gt.transformed(M));
  const Trajectory aligned = alignedTrajectory(gt.transformed(M), r);
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_LT((aligned[i].pose.matrix() - gt[i].pose.matrix()).norm(), 1e-9);
  }
}

TEST(Rpe, IdenticalTrajectoriesGiveZero) {
  const Trajectory gt = makePath(200);
  for (const DeltaUnit u : {DeltaUnit::kSeconds, DeltaUnit::kFrames, DeltaUnit::kMetres,
                            DeltaUnit::kRadians, DeltaUnit::kDegrees}) {
    RpeOptions opt;
    opt.unit = u;
    opt.delta = u == DeltaUnit::kFrames ? 10 : (u == DeltaUnit::kDegrees ? 5.0 : 0.2);
    const RpeResult r = computeRpe(gt, gt, opt);
    EXPECT_GE(r.trans.count, 2u);
    EXPECT_LT(r.trans.max, 1e-12);
    EXPECT_LT(r.rot.max, 1e-5);  // acos near 1 amplifies rounding: ~1e-6 deg
  }
}

TEST(Rpe, InvariantToRigidMotionOfEstimate) {
  const Trajectory gt = makePath(200);
  const Trajectory est = perturb(gt, 0.002, 7);
  const SE3 M = SE3::exp((Vec6() << 5, -2, 1, 0.3, -1.0, 2.0).finished());
  const RpeResult a = computeRpe(gt, est);
  const RpeResult b = computeRpe(gt, est.transformed(M));
  EXPECT_EQ(a.trans.count, b.trans.count);
  EXPECT_NEAR(a.trans.rmse, b.trans.rmse, 1e-9);
  EXPECT_NEAR(a.rot.rmse, b.rot.rmse, 1e-6);
}

TEST(Rpe, FixedDeltaPairCountFollowsScript) {
  // 30 Hz, 100 poses (3.3 s): pairs for i whose t_i + 1 s is not closest to the last pose.
  const Trajectory gt = makePath(100);
  const RpeResult r = computeRpe(gt, gt);
  // closest to t_i + 1 is index i + 30 while i + 30 < 99; i = 69 maps to 99 (the last): skipped.
  EXPECT_EQ(r.trans.count, 69u + 30u - 30u);
  RpeOptions frames;
  frames.unit = DeltaUnit::kFrames;
  frames.delta = 1;
  EXPECT_EQ(computeRpe(gt, gt, frames).trans.count, 98u);
}

TEST(Rpe, TumAllPairsIncludesEveryOrderedPair) {
  const Trajectory gt = makePath(20);
  RpeOptions opt;
  opt.all_pairs = true;
  EXPECT_EQ(computeRpe(gt, gt, opt).trans.count, 400u);
}

TEST(Rpe, EvoConsecutiveAndAllPairs) {
  const Trajectory gt = makePath(101);
  RpeOptions opt;
  opt.mode = Mode::kEvo;
  opt.unit = DeltaUnit::kFrames;
  opt.delta = 10;
  EXPECT_EQ(computeRpe(gt, gt, opt).trans.count, 10u);
  opt.all_pairs = true;
  EXPECT_EQ(computeRpe(gt, gt, opt).trans.count, 91u);
  opt.unit = DeltaUnit::kSeconds;
  EXPECT_THROW(computeRpe(gt, gt, opt), core::ParameterError);
}

TEST(Rpe, KnownConstantRelativeError) {
  // Estimate advances 1 cm more per frame along x of the body frame than the ground truth.
  Trajectory gt, est;
  for (int i = 0; i < 60; ++i) {
    gt.push_back(i / 30.0, SE3(core::Mat3::Identity(), Vec3(0.1 * i, 0, 0)));
    est.push_back(i / 30.0, SE3(core::Mat3::Identity(), Vec3(0.11 * i, 0, 0)));
  }
  RpeOptions opt;
  opt.unit = DeltaUnit::kFrames;
  opt.delta = 1;
  const RpeResult r = computeRpe(gt, est, opt);
  EXPECT_NEAR(r.trans.rmse, 0.01, 1e-12);
  EXPECT_NEAR(r.trans.std, 0.0, 1e-12);
}

TEST(Rpe, ErrorsOnNoOverlap) {
  const Trajectory gt = makePath(50, 1.0 / 30.0, 0.0);
  const Trajectory far = makePath(50, 1.0 / 30.0, 1000.0);
  EXPECT_THROW(computeRpe(gt, far), core::ComputeError);
}

TEST(Rpe, TumFindClosestIndexMatchesScript) {
  const std::vector<double> v{0.0, 1.0, 2.0, 3.0, 10.0};
  EXPECT_EQ(tumFindClosestIndex(v, -1.0), 0u);
  EXPECT_EQ(tumFindClosestIndex(v, 2.0), 2u);
  EXPECT_EQ(tumFindClosestIndex(v, 2.4), 2u);
  EXPECT_EQ(tumFindClosestIndex(v, 2.6), 3u);
  EXPECT_EQ(tumFindClosestIndex(v, 7.0), 4u);
  EXPECT_EQ(tumFindClosestIndex(v, 99.0), 4u);
  // Exact tie between 0 and 1: the bisection visits index 2, then 1 (|1-0.5| < |0-0.5| is
  // false against the initial best 0), so the script returns 0.
  EXPECT_EQ(tumFindClosestIndex(v, 0.5), 0u);
}

}  // namespace
}  // namespace tessera::eval
