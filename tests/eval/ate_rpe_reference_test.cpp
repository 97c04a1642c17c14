// The reference numbers of ../shared/data/README.md (computed there with the official TUM
// scripts and with evo) reproduced to 6 significant digits, pair counts exact.
#include <gtest/gtest.h>

#include "datasets/tum_trajectory.h"
#include "eval/ate.h"
#include "eval/rpe.h"
#include "tests/testing/test_data.h"

namespace tessera::eval {
namespace {

class Fr2DeskReference : public ::testing::Test {
 protected:
  void SetUp() override {
    gt_path_ = testing::sharedDataPath("trajectories/fr2_desk_groundtruth.txt");
    est_path_ = testing::sharedDataPath("trajectories/fr2_desk_ORB.txt");
    if (gt_path_.empty() || est_path_.empty()) {
      GTEST_SKIP() << "shared data 'trajectories/fr2_desk_*.txt' not found under "
                   << testing::sharedDataDir() << " (set TESSERA_DATA)";
    }
    gt_ = datasets::readTumTrajectory(gt_path_);
    est_ = datasets::readTumTrajectory(est_path_);
  }
  std::string gt_path_, est_path_;
  core::Trajectory gt_, est_;
};

// 6 significant digits of values around 1e-2 m: an absolute tolerance of half a unit in the
// 6th printed decimal (the scripts print %f).
constexpr double kHalfUlpPrinted = 0.5e-6;

TEST_F(Fr2DeskReference, FileSizes) {
  // 20957 pose lines, one stamp (1311868229.5760) twice: the later line wins, as in the scripts.
  EXPECT_EQ(gt_.size(), 20956u);
  EXPECT_EQ(est_.size(), 2893u);
}

TEST_F(Fr2DeskReference, TumAte) {
  const AteResult r = computeAte(gt_, est_);
  EXPECT_EQ(r.stats.count, 2223u);
  EXPECT_NEAR(r.stats.rmse, 0.008144, kHalfUlpPrinted);
  EXPECT_NEAR(r.stats.mean, 0.007514, kHalfUlpPrinted);
  EXPECT_NEAR(r.stats.max, 0.024329, kHalfUlpPrinted);
}

TEST_F(Fr2DeskReference, TumRpeOneSecond) {
  const RpeResult r = computeRpe(gt_, est_);
  EXPECT_EQ(r.trans.count, 1998u);
  EXPECT_NEAR(r.trans.rmse, 0.007161, kHalfUlpPrinted);
  EXPECT_NEAR(r.trans.mean, 0.006502, kHalfUlpPrinted);
  EXPECT_NEAR(r.rot.rmse, 0.455005, kHalfUlpPrinted);
}

TEST_F(Fr2DeskReference, EvoAte) {
  AteOptions opt;
  opt.mode = Mode::kEvo;
  const AteResult r = computeAte(gt_, est_, opt);
  EXPECT_EQ(r.stats.count, 2174u);
  EXPECT_NEAR(r.stats.rmse, 0.008119, kHalfUlpPrinted);
  EXPECT_NEAR(r.stats.mean, 0.007492, kHalfUlpPrinted);
  EXPECT_NEAR(r.stats.max, 0.024300, kHalfUlpPrinted);
}

TEST_F(Fr2DeskReference, CompositionOrderMattersAtThirtyFrames) {
  // EVALUATION.md: dEst dGT^-1 (TUM) vs dGT^-1 dEst (evo) differ by about 13 % at 30 frames.
  RpeOptions tum;
  tum.delta = 30;
  tum.unit = DeltaUnit::kFrames;
  RpeOptions evo = tum;
  evo.mode = Mode::kEvo;
  evo.all_pairs = true;
  const double a = computeRpe(gt_, est_, tum).trans.rmse;
  const double b = computeRpe(gt_, est_, evo).trans.rmse;
  EXPECT_GT(std::abs(a - b) / b, 0.05);
  EXPECT_LT(std::abs(a - b) / b, 0.25);
}

TEST_F(Fr2DeskReference, Sim3ScaleNearOneForMetricEstimate) {
  AteOptions opt;
  opt.align = AlignMode::kSim3;
  const AteResult r = computeAte(gt_, est_, opt);
  EXPECT_NEAR(r.alignment.scale, 1.0, 0.05);
  EXPECT_LE(r.stats.rmse, computeAte(gt_, est_).stats.rmse + 1e-12);
}

}  // namespace
}  // namespace tessera::eval
