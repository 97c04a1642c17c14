#include "slam/motion/merge_scores.h"

#include <gtest/gtest.h>

#include <limits>

#include "slam/motion/rigid_bodies.h"
#include "tests/motion/synthetic_planes.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;
using testing::motionOf;
using testing::Patch;
using testing::syntheticObservation;

TEST(MergeScore, ClosedFormMinimisesTheEntropyRegularisedEdgeObjective) {
  MultimotionOptions o;
  for (const double tau : {0.5, 3.0, 10.0}) {
    o.tau = tau;
    for (const double f : {0.0, 10.0, 25.0, 30.0, 35.0, 60.0}) {
      const double b = mergeScore(f, o);
      ASSERT_GE(b, 0.0);
      ASSERT_LE(b, 1.0);
      // Grid over (0, 1): nothing beats the closed form.
      for (int k = 1; k < 1000; ++k) {
        const double x = k / 1000.0;
        EXPECT_GE(edgeObjective(x, f, o), edgeObjective(b, f, o) - 1e-12)
            << "tau " << tau << " f " << f;
      }
    }
  }
}

TEST(MergeScore, TendsToTheHardSolutionAsTauVanishes) {
  MultimotionOptions soft, hard;
  hard.tau = 0.0;
  for (const double f : {0.0, 20.0, 29.0, 31.0, 50.0, 1e4}) {
    // tau = 0: the exact minimiser of the linear objective b (lambda_1 f - lambda_2).
    const double b_hard = mergeScore(f, hard);
    EXPECT_EQ(b_hard, f < hard.lambda_2 / hard.lambda_1 ? 1.0 : 0.0);
    EXPECT_LE(edgeObjective(b_hard, f, hard), edgeObjective(1.0 - b_hard, f, hard));
    for (const double tau : {1e-2, 1e-4, 1e-8}) {
      soft.tau = tau;
      EXPECT_NEAR(mergeScore(f, soft), b_hard, 1e-12 + std::exp(-1.0 / tau)) << f << " " << tau;
    }
  }
  EXPECT_EQ(mergeScore(hard.lambda_2, hard), 0.5);
  // The default: b > 0.9 below f = lambda_2 - tau ln 9, b < 0.1 above lambda_2 + tau ln 9.
  const double edge = soft.lambda_2;
  soft.tau = 3.0;
  EXPECT_GT(mergeScore(edge - 3.0 * std::log(9.0) - 0.01, soft), 0.9);
  EXPECT_LT(mergeScore(edge + 3.0 * std::log(9.0) + 0.01, soft), 0.1);
  // Stable on the tails.
  EXPECT_EQ(mergeScore(1e9, soft), 0.0);
  EXPECT_EQ(mergeScore(-1e9, soft), 1.0);
}

TEST(MergeScore, MergeLimitIsWhereTheScoreCrossesTheThreshold) {
  MultimotionOptions o;
  EXPECT_NEAR(mergeLimit(o), 23.41, 0.01);  // lambda_2 30, lambda_1 1, tau 3: 30 - 3 ln 9
  EXPECT_NEAR(mergeScore(mergeLimit(o), o), o.merge_threshold, 1e-12);
  o.lambda_1 = 2.0;
  o.merge_threshold = 0.5;
  EXPECT_NEAR(mergeLimit(o), o.lambda_2 / 2.0, 1e-12);
  o.tau = 0.0;
  EXPECT_NEAR(mergeLimit(o), o.lambda_2 / 2.0, 1e-12);
  o.lambda_1 = 0.0;
  EXPECT_TRUE(std::isinf(mergeLimit(o)));
}

TEST(MotionDiscrepancy, IsSmallForOneMotionAndGrowsWithTheDifference) {
  std::mt19937 rng(11);
  const PlaneMotionOptions opt;
  Patch a, b;
  a.centre = Vec3(-0.35, 0, 2);
  b.centre = Vec3(0.35, 0, 2);
  b.axis_u = Vec3(0, 0, 1);  // a perpendicular neighbour, like two faces of a box
  b.axis_v = Vec3(0, 1, 0);
  const SE3 T = motionOf(0.02, 0.0, 0.01, 0.0, 1.0, 0.0);
  const PlaneObservation oa = syntheticObservation(a, T, 0, {}, rng);
  double last = -1.0;
  for (const double dx : {0.0, 0.005, 0.01, 0.02}) {
    const PlaneObservation ob =
        syntheticObservation(b, motionOf(dx, 0, 0, 0, 0, 0) * T, 1, {}, rng);
    const std::vector<PlaneMotion> m = estimatePlaneMotions({oa, ob}, opt);
    const MotionDiscrepancy d = motionDiscrepancy(oa, m[0], ob, m[1], opt);
    EXPECT_TRUE(d.used_i && d.used_j);
    EXPECT_GE(d.side_i, -1e-6);  // the own optimum is the minimum
    EXPECT_GE(d.side_j, -1e-6);
    // One motion: the likelihood-ratio statistic, chi-square 6 dof (99.9 %: 22.5); 1 cm apart:
    // beyond lambda_2 + tau ln 9 = 36.6 (b < 0.1).
    if (dx == 0.0) {
      EXPECT_LT(d.f, 22.5);
    }
    if (dx >= 0.01) {
      EXPECT_GT(d.f, 36.6);
    }
    EXPECT_LE(d.f, d.cross);
    // translationDetectionPower bounds f for a translated neighbour: f ~ dx^T P dx >= dx^2 power
    // (noise aside).
    if (dx > 0.0) {
      const double power = translationDetectionPower(m[0], m[1]);
      EXPECT_GT(power, 0.0);
      EXPECT_GT(d.shared, 0.5 * dx * dx * power) << dx;
    }
    EXPECT_GT(d.f, last);
    last = d.f;
  }
}

TEST(TranslationDetectionPower, IsTheParallelSumOfTheTranslationInformation) {
  PlaneMotion a, b;
  a.own_information = core::Mat6::Identity();
  b.own_information = core::Mat6::Identity();
  a.own_information.topLeftCorner<3, 3>() *= 4e4;  // 1 / (5 mm)^2
  b.own_information.topLeftCorner<3, 3>() *= 1e4;  // 1 / (1 cm)^2
  EXPECT_NEAR(translationDetectionPower(a, b), 4e4 * 1e4 / 5e4, 1e-3);
  EXPECT_NEAR(translationDetectionPower(a, b), translationDetectionPower(b, a), 1e-6);
  // A bare plane term observes no in-plane translation: the test cannot see a box slide.
  b.own_information(0, 0) = 0.0;
  EXPECT_LT(translationDetectionPower(a, b), 1e-3);
  b.own_information(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(translationDetectionPower(a, b), 0.0);
}

TEST(SmoothnessWeight, IsBOnlyAsFarAsTheTestCouldSeeTheReferenceMotion) {
  PlaneMotion strong, weak, bare;
  strong.own_information = 1e7 * core::Mat6::Identity();  // 0.3 mm per axis
  weak.own_information = 4e2 * core::Mat6::Identity();    // 5 cm per axis
  bare.own_information = strong.own_information;
  bare.own_information.topLeftCorner<2, 2>().setZero();  // no in-plane translation observed
  const double d = 0.005, lambda_2 = 30.0;
  EXPECT_DOUBLE_EQ(smoothnessWeight(0.8, strong, strong, 0.0, lambda_2), 0.8);  // the paper's
  // Two 0.3 mm planes: power 5e6, a 5 mm slide raises f by 125 > lambda_2: full weight.
  EXPECT_DOUBLE_EQ(smoothnessWeight(0.8, strong, strong, d, lambda_2), 0.8);
  // One 5 cm plane: the pair's power ~400, a 5 mm slide ~0.01 units: b = 1 says nothing.
  const double w = smoothnessWeight(1.0, strong, weak, d, lambda_2);
  EXPECT_NEAR(w, d * d * translationDetectionPower(strong, weak) / lambda_2, 1e-12);
  EXPECT_LT(w, 0.001);
  EXPECT_LT(smoothnessWeight(1.0, strong, bare, d, lambda_2), 1e-6);
  // Monotone in d up to b.
  EXPECT_LT(smoothnessWeight(1.0, strong, weak, 0.05, lambda_2),
            smoothnessWeight(1.0, strong, weak, 0.2, lambda_2));
  EXPECT_DOUBLE_EQ(smoothnessWeight(0.6, strong, weak, 10.0, lambda_2), 0.6);
}

TEST(MotionDiscrepancy, LeavesOutTheSideEvaluatedAtAWeakMotion) {
  std::mt19937 rng(12);
  const PlaneMotionOptions opt;
  const SE3 T = motionOf(0.02, 0.0, 0.01, 0.0, 1.0, 0.0);
  const PlaneObservation strong = syntheticObservation(Patch{}, T, 0, {}, rng);
  testing::SyntheticOptions few;
  few.keypoints = 0;
  Patch side;
  side.centre = Vec3(0.5, 0, 2.2);
  side.axis_u = Vec3(0, 0, 1);
  const PlaneObservation weak = syntheticObservation(side, T, 1, few, rng);
  ASSERT_EQ(weak.status, PlaneMotionStatus::kPlanePrior);
  const std::vector<PlaneMotion> m = estimatePlaneMotions({strong, weak}, opt);
  const MotionDiscrepancy d = motionDiscrepancy(strong, m[0], weak, m[1], opt);
  EXPECT_FALSE(d.used_i);  // strong's data at weak's (prior-filled) motion: not evidence
  EXPECT_TRUE(d.used_j);
  EXPECT_GT(d.side_i, 40.0);  // it would have separated two planes of one body
  EXPECT_EQ(d.cross, d.side_j);
  EXPECT_LT(d.f, 5.0);  // the strong motion explains the weak plane
  const MotionDiscrepancy r = motionDiscrepancy(weak, m[1], strong, m[0], opt);
  EXPECT_EQ(r.cross, d.cross);  // symmetric
  EXPECT_NEAR(r.f, d.f, 0.01);  // up to the linearisation of the shared motion
}

TEST(GroupPlanes, ComponentsAndWeakPlanesThatDoNotBridge) {
  // 0-1 merged (measured), 2-3 merged (measured), 4 weak merges with 1 (f 5) and 2 (f 2), 5
  // weak merges with 4 only, 6 isolated, 7-8 weak pair.
  std::vector<PlaneEdgeScore> e{
      {0, 1, 100, 1.0, 0.99}, {2, 3, 100, 1.0, 0.99}, {1, 4, 50, 5.0, 0.99}, {2, 4, 40, 2.0, 0.99},
      {4, 5, 30, 0.0, 0.99},  {1, 2, 80, 500.0, 0.0}, {7, 8, 10, 0.0, 0.95}, {3, 6, 10, 80.0, 0.5}};
  const std::vector<bool> measured{true, true, true, true, false, false, true, false, false};
  const PlaneGrouping g = groupPlanes(9, e, measured, 0.9);
  const std::vector<std::vector<int>> expected{{0, 1}, {2, 3, 4}, {5}, {6}, {7, 8}};
  EXPECT_EQ(g.bodies, expected);
  EXPECT_EQ(g.body_of_plane, (std::vector<int>{0, 0, 1, 1, 1, 2, 3, 4, 4}));
  // Same result for any edge order.
  std::reverse(e.begin(), e.end());
  EXPECT_EQ(groupPlanes(9, e, measured, 0.9).bodies, expected);
  // With a margin of 4.39 plane 4 (f 2 against 5) is ambiguous and stays apart (with 5).
  const std::vector<std::vector<int>> apart{{0, 1}, {2, 3}, {4, 5}, {6}, {7, 8}};
  EXPECT_EQ(groupPlanes(9, e, measured, 0.9, 4.39).bodies, apart);
  EXPECT_EQ(groupPlanes(9, e, measured, 0.9, 2.9).bodies, expected);
  // Ties between two measured neighbours go to the longer border.
  const std::vector<PlaneEdgeScore> tie{{0, 2, 10, 1.0, 0.95}, {1, 2, 20, 1.0, 0.95}};
  EXPECT_EQ(groupPlanes(3, tie, {true, true, false}, 0.9).body_of_plane,
            (std::vector<int>{0, 1, 1}));
}

TEST(GroupPlanes, AUnionCheckStopsAChainOfPairwiseMerges) {
  // 0-1 and 1-2 both pass pairwise; the check refuses to join {0, 1} with {2}.
  const std::vector<PlaneEdgeScore> e{{0, 1, 10, 1.0, 0.99}, {1, 2, 10, 2.0, 0.99}};
  const std::vector<bool> measured(3, true);
  int calls = 0;
  const MergeCheck refuse_three = [&](const std::vector<int>& a, const std::vector<int>& b) {
    ++calls;
    return a.size() + b.size() < 3;
  };
  const PlaneGrouping g = groupPlanes(3, e, measured, 0.9, 0.0, refuse_three);
  EXPECT_EQ(g.bodies, (std::vector<std::vector<int>>{{0, 1}, {2}}));
  EXPECT_EQ(calls, 2);  // the lower-f edge first: {0} + {1}, then {0, 1} + {2}
  EXPECT_EQ(groupPlanes(3, e, measured, 0.9).bodies.size(), 1u);  // plain components
}

TEST(GroupDiscrepancy, IsTheLikelihoodRatioOfWholeGroups) {
  // Four coplanar patches in a row, two by two with a 1 cm relative slide: each pair within a
  // group is consistent, the groups are not, even though the weakest single edge might pass.
  std::mt19937 rng(13);
  const PlaneMotionOptions opt;
  const SE3 T = motionOf(0.01, 0, 0.02, 0, 0.5, 0), U = motionOf(0.01, 0, 0, 0, 0, 0) * T;
  std::vector<PlaneObservation> obs;
  for (int k = 0; k < 4; ++k) {
    Patch p;
    p.centre = Vec3(-0.9 + 0.6 * k, 0, 2);
    p.half_u = p.half_v = 0.25;
    obs.push_back(syntheticObservation(p, k < 2 ? T : U, k, {}, rng));
  }
  const std::vector<PlaneMotion> m = estimatePlaneMotions(obs, opt);
  EXPECT_LT(groupDiscrepancy({0}, {1}, obs, m, opt), 22.5);
  EXPECT_LT(groupDiscrepancy({2}, {3}, obs, m, opt), 22.5);
  const double single = motionDiscrepancy(obs[1], m[1], obs[2], m[2], opt).shared;
  EXPECT_NEAR(groupDiscrepancy({1}, {2}, obs, m, opt), single, 0.05 * single + 0.5);
  EXPECT_GT(groupDiscrepancy({0, 1}, {2, 3}, obs, m, opt), 1.5 * single);
}

}  // namespace
}  // namespace tessera::motion
