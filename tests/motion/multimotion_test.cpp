// Multimotion segmentation (eq. 3) on synthetic plane observations: exact control over which
// planes move how, so every degenerate case the rendered tests cannot pin down is covered.
#include "slam/motion/multimotion.h"

#include <gtest/gtest.h>

#include <cstring>
#include <opencv2/core/utility.hpp>

#include "slam/core/error.h"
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

Patch patch(const Vec3& centre, const Vec3& u, const Vec3& v, double hu, double hv) {
  Patch p;
  p.centre = centre;
  p.axis_u = u;
  p.axis_v = v;
  p.half_u = hu;
  p.half_v = hv;
  return p;
}

// Egocentric motion of a body that rotates by `deg` about the vertical (camera y) axis through
// `centre` and translates by `t` relative to the static world, seen by a camera moving by Tc:
// T = Tc M with M the body's motion expressed in the current camera frame.
SE3 bodyMotion(const SE3& Tc, const Vec3& centre, double deg, const Vec3& t = Vec3::Zero()) {
  const SE3 to(core::Mat3::Identity(), centre), back(core::Mat3::Identity(), -centre);
  const SE3 R(core::expSO3(Vec3(0, deg * M_PI / 180.0, 0)), Vec3::Zero());
  return Tc * SE3(core::Mat3::Identity(), t) * to * R * back;
}

// A room corner (floor 0, back wall 1) with two 0.8 / 0.7 m boxes on the floor, front and side
// face each (box A: 2, 3; box B: 4, 5). Planes are listed largest first, as segmentFrame does.
struct Scene {
  std::vector<PlaneObservation> obs;
  segment::RegionGraph graph;
  std::vector<int> gt;  // 0 static, 1 box A, 2 box B
};

Scene boxScene(const SE3& Tc, const SE3& Ta, const SE3& Tb, unsigned seed, int box_keypoints = 40,
               double noise_scale = 1.0) {
  std::mt19937 rng(seed);
  testing::SyntheticOptions big, box;
  big.keypoints = 150;
  box.keypoints = box_keypoints;
  big.noise_scale = box.noise_scale = noise_scale;
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY(), Z = Vec3::UnitZ();
  Scene s;
  s.obs.push_back(syntheticObservation(patch(Vec3(0, 0.8, 2.6), X, Z, 1.5, 1.0), Tc, 0, big, rng));
  s.obs.push_back(syntheticObservation(patch(Vec3(0, -0.2, 3.6), X, Y, 2.0, 1.0), Tc, 1, big, rng));
  s.obs.push_back(
      syntheticObservation(patch(Vec3(-0.6, 0.4, 2.0), X, Y, 0.4, 0.4), Ta, 2, box, rng));
  s.obs.push_back(
      syntheticObservation(patch(Vec3(-0.2, 0.4, 2.4), Z, Y, 0.4, 0.4), Ta, 3, box, rng));
  s.obs.push_back(
      syntheticObservation(patch(Vec3(0.8, 0.45, 2.2), X, Y, 0.35, 0.35), Tb, 4, box, rng));
  s.obs.push_back(
      syntheticObservation(patch(Vec3(0.45, 0.45, 2.55), Z, Y, 0.35, 0.35), Tb, 5, box, rng));
  s.graph = testing::graphOf(6, {{0, 1}, {0, 2}, {0, 3}, {2, 3}, {0, 4}, {0, 5}, {4, 5}});
  s.gt = {0, 0, 1, 1, 2, 2};
  return s;
}

const Vec3 kBoxA(-0.6, 0.4, 2.4), kBoxB(0.8, 0.45, 2.55);
const SE3 kCamera = motionOf(0.01, 0.0, 0.02, 0.0, 1.0, 0.0);

// Bodies as sets of ground-truth labels: pure and complete when every body has one label and
// every label one body.
std::vector<std::vector<int>> bodiesByLabel(const MultimotionResult& r,
                                            const std::vector<int>& gt) {
  std::vector<std::vector<int>> out;
  for (const RigidBody& b : r.bodies) {
    std::vector<int> labels;
    for (int i : b.planes) labels.push_back(gt[i]);
    std::sort(labels.begin(), labels.end());
    labels.erase(std::unique(labels.begin(), labels.end()), labels.end());
    out.push_back(labels);
  }
  return out;
}

TEST(Multimotion, IdenticalMotionsEverywhereGiveOneBody) {
  for (unsigned seed = 1; seed <= 5; ++seed) {
    const Scene s = boxScene(kCamera, kCamera, kCamera, seed);
    const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
    ASSERT_EQ(r.bodies.size(), 1u) << r.summary();
    for (const PlaneEdgeScore& e : r.edges)
      EXPECT_GT(e.score, 0.9) << e.a << "-" << e.b << " f " << e.f;
    EXPECT_TRUE(r.bodies[0].prior.reliable);
    EXPECT_EQ(r.bodies[0].prior.keypoints, 2 * 150 + 4 * 40);
    EXPECT_LT(translationError(r.bodies[0].prior.T, kCamera), 0.005);
    EXPECT_LT(rotationErrorDeg(r.bodies[0].prior.T, kCamera), 0.1);
  }
}

TEST(Multimotion, TestsCalibratedOnEarlierFramesStopSplittingAnOverConfidentStaticScene) {
  // The keypoints' true noise is 3x the model's standard deviations (a real sensor's
  // situation, statistic_calibration.h): the static scene splits. Calibrated on the statistics
  // of earlier frames of the same sensor it is one body, and boxes moving 3 cm still separate.
  StatisticCalibration calibration{MultimotionOptions{}};  // 30 frames, q 0.1, 50 values
  int split = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    const Scene s = boxScene(kCamera, kCamera, kCamera, seed, 40, 3.0);
    split += segmentMultimotion(s.obs, s.graph).bodies.size() > 1;
    // The loop of tessera run: this frame under the scales of the frames before it.
    const MultimotionResult r =
        segmentMultimotion(s.obs, s.graph, {}, {}, nullptr, nullptr, calibration.scales());
    // The merged edges' raw f (every plane is measured here).
    int merged = 0;
    for (const PlaneEdgeScore& e : r.edges) merged += e.score > 0.9;
    EXPECT_EQ(r.samples.frame.size(), static_cast<size_t>(merged));
    EXPECT_EQ(r.scales.frame, calibration.scales().frame);
    calibration.push(r.samples);
  }
  EXPECT_GE(split, 20);
  const StatisticScales scales = calibration.scales();
  // 9 = 3^2 on the keypoints; the plane terms are exact, and only merged pairs count.
  EXPECT_GT(scales.frame, 2.0);
  EXPECT_LT(scales.frame, 12.0);
  const SE3 Ta = bodyMotion(kCamera, kBoxA, 0.0, Vec3(0.03, 0, 0));
  const SE3 Tb = bodyMotion(kCamera, kBoxB, 0.0, Vec3(0, 0, -0.03));
  int one = 0, one_uncalibrated = 0;
  for (unsigned seed = 41; seed <= 50; ++seed) {
    const Scene still = boxScene(kCamera, kCamera, kCamera, seed, 40, 3.0);
    one += segmentMultimotion(still.obs, still.graph, {}, {}, nullptr, nullptr, scales)
               .bodies.size() == 1;
    one_uncalibrated += segmentMultimotion(still.obs, still.graph).bodies.size() == 1;
    const Scene moving = boxScene(kCamera, Ta, Tb, seed, 40, 3.0);
    const MultimotionResult m =
        segmentMultimotion(moving.obs, moving.graph, {}, {}, nullptr, nullptr, scales);
    EXPECT_EQ(bodiesByLabel(m, moving.gt), (std::vector<std::vector<int>>{{0}, {1}, {2}}))
        << seed << "\n"
        << m.summary();
  }
  EXPECT_GE(one, 8) << "uncalibrated " << one_uncalibrated;
  EXPECT_LE(one_uncalibrated, 5);
}

TEST(Multimotion, DisconnectedPlanesWithOneMotionBecomeOneBody) {
  // The floor cut in two by a box (no E_p edge between its halves): the group test joins the
  // halves (merge_disconnected), never the moving boxes; the paper's components keep them apart.
  const SE3 Ta = bodyMotion(kCamera, kBoxA, 0.0, Vec3(0.02, 0, 0));
  const SE3 Tb = bodyMotion(kCamera, kBoxB, 0.0, Vec3(-0.02, 0, 0));
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Scene s = boxScene(kCamera, Ta, Tb, seed);
    s.graph = testing::graphOf(6, {{0, 2}, {0, 3}, {2, 3}, {0, 4}, {0, 5}, {4, 5}});  // 1 alone
    const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
    EXPECT_EQ(bodiesByLabel(r, s.gt), (std::vector<std::vector<int>>{{0}, {1}, {2}}))
        << r.summary();
    EXPECT_EQ(r.body_of_plane[1], r.body_of_plane[0]);
    MultimotionOptions paper;
    paper.merge_disconnected = false;
    EXPECT_EQ(segmentMultimotion(s.obs, s.graph, paper).bodies.size(), 4u);
  }
}

TEST(Multimotion, BoxesMovingOneCentimetreOrHalfADegreeApartAreSeparated) {
  // A pairwise test separates two planes when the motion difference displaces the weaker
  // plane's N keypoints by d with N (d / sigma)^2 well above lambda_2 (sigma ~ 5-8 mm per
  // coordinate at 2 m for the depth-noise model): 1 cm, or 0.5 deg about an axis through the
  // camera (1.7 cm at 2 m), with 40 keypoints per face. 0.5 deg about a box's own vertical axis
  // moves its faces by only 0.4 m x 0.5 deg = 3.5 mm, below the detection limit at this noise
  // (docs/motion.md); 1.5 deg about the own axis moves them by 1 cm and is separated.
  const SE3 yaw = motionOf(0, 0, 0, 0, 0.5, 0), pitch = motionOf(0, 0, 0, -0.5, 0, 0);
  struct Case {
    const char* what;
    SE3 Ta, Tb;
    int keypoints;
    double noise;
  };
  const std::vector<Case> cases{
      {"1 cm / -1 cm sideways", bodyMotion(kCamera, kBoxA, 0.0, Vec3(0.01, 0, 0)),
       bodyMotion(kCamera, kBoxB, 0.0, Vec3(-0.01, 0, 0)), 40, 1.0},
      {"1 cm forward / 1 cm up", bodyMotion(kCamera, kBoxA, 0.0, Vec3(0, 0, 0.01)),
       bodyMotion(kCamera, kBoxB, 0.0, Vec3(0, -0.01, 0)), 40, 1.0},
      {"0.5 deg yaw / pitch about the camera", kCamera * yaw, kCamera * pitch, 40, 1.0},
      {"1.5 deg about their own axes", bodyMotion(kCamera, kBoxA, 1.5),
       bodyMotion(kCamera, kBoxB, -1.5), 40, 1.0},
      {"large: 5 cm and 3 deg", bodyMotion(kCamera, kBoxA, 3.0, Vec3(0.05, 0, 0)),
       bodyMotion(kCamera, kBoxB, -2.0, Vec3(0, 0, -0.04)), 40, 1.0},
  };
  for (const Case& c : cases) {
    for (unsigned seed = 1; seed <= 4; ++seed) {
      const Scene s = boxScene(kCamera, c.Ta, c.Tb, seed, c.keypoints, c.noise);
      const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
      EXPECT_EQ(bodiesByLabel(r, s.gt), (std::vector<std::vector<int>>{{0}, {1}, {2}}))
          << c.what << " seed " << seed << "\n"
          << r.summary();
      if (r.bodies.size() != 3) continue;
      const SE3 truth[3] = {kCamera, c.Ta, c.Tb};
      for (int m = 0; m < 3; ++m) {
        EXPECT_LT(translationError(r.bodies[m].prior.T, truth[m]), m == 0 ? 0.01 : 0.02) << c.what;
        EXPECT_LT(rotationErrorDeg(r.bodies[m].prior.T, truth[m]), m == 0 ? 0.5 : 1.0) << c.what;
      }
    }
  }
}

TEST(Multimotion, ParallelPlanesSlidingInPlaneAreSeparatedByTheirKeypointsOnly) {
  // Two coplanar neighbours (one wall in two segments, or two box fronts side by side); one
  // slides 1 cm along the wall. The plane term sees the same plane either way.
  const Vec3 X = Vec3::UnitX(), Y = Vec3::UnitY();
  for (const double slide : {0.01, 0.02}) {
    std::mt19937 rng(31);
    const SE3 Ta = kCamera, Tb = motionOf(slide, 0, 0, 0, 0, 0) * kCamera;
    std::vector<PlaneObservation> obs{
        syntheticObservation(patch(Vec3(-0.4, 0, 2), X, Y, 0.35, 0.35), Ta, 0, {}, rng),
        syntheticObservation(patch(Vec3(0.4, 0, 2), X, Y, 0.35, 0.35), Tb, 1, {}, rng)};
    const segment::RegionGraph g = testing::graphOf(2, {{0, 1}});
    const MultimotionResult r = segmentMultimotion(obs, g);
    EXPECT_EQ(r.bodies.size(), 2u) << r.summary();
    EXPECT_LT(r.edges[0].score, 0.1);
    // The plane terms alone: each plane's q is explained by the other's motion.
    std::vector<PlaneObservation> planes_only = obs;
    for (PlaneObservation& o : planes_only) o.pairs.clear();
    const PlaneMotionOptions po;
    const double f_planes =
        planeCost(planes_only[0], r.planes[1].T, po) + planeCost(planes_only[1], r.planes[0].T, po);
    EXPECT_LT(f_planes, 10.0);      // far below lambda_2: would merge
    EXPECT_GT(r.edges[0].f, 36.6);  // b < 0.1
  }
}

TEST(Multimotion, ASinglePlaneInViewIsOneBody) {
  std::mt19937 rng(41);
  testing::SyntheticOptions so;
  so.keypoints = 200;
  so.outlier_fraction = 0.2;
  Patch wall;
  wall.half_u = 1.0;
  wall.half_v = 0.8;
  const std::vector<PlaneObservation> obs{syntheticObservation(wall, kCamera, 0, so, rng)};
  const MultimotionResult r = segmentMultimotion(obs, testing::graphOf(1, {}));
  ASSERT_EQ(r.bodies.size(), 1u);
  EXPECT_TRUE(r.edges.empty());
  EXPECT_EQ(r.t_steps, 1);
  EXPECT_TRUE(r.bodies[0].prior.reliable);
  EXPECT_NEAR(r.bodies[0].prior.inlier_ratio, 0.8, 0.05);
  EXPECT_LT(translationError(r.bodies[0].prior.T, kCamera), 0.01);
  EXPECT_LT(rotationErrorDeg(r.bodies[0].prior.T, kCamera), 0.5);
}

TEST(Multimotion, APlaneWithoutKeypointsJoinsOneNeighbourAndBridgesNothing) {
  // Scene with box A's side face stripped of keypoints: it borders the floor (static) and box
  // A's front (moving). It must end up in exactly one of them, and they stay apart.
  const SE3 Ta = bodyMotion(kCamera, kBoxA, 0.0, Vec3(0.03, 0, 0));
  for (unsigned seed = 1; seed <= 3; ++seed) {
    Scene s = boxScene(kCamera, Ta, kCamera, seed);
    s.obs[3].pairs.clear();
    s.obs[3].status = classifyObservation(s.obs[3], {});
    ASSERT_EQ(s.obs[3].status, PlaneMotionStatus::kPlanePrior);
    const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
    EXPECT_EQ(r.planes[3].status, PlaneMotionStatus::kPlanePrior);
    EXPECT_NE(r.body_of_plane[0], r.body_of_plane[2]) << r.summary();
    // The face moves with box A (3 cm along x, which its own plane term sees: the side face's
    // normal is x) and therefore goes with it.
    EXPECT_EQ(r.body_of_plane[3], r.body_of_plane[2]) << r.summary();
    const RigidBody& a = r.bodies[r.body_of_plane[2]];
    EXPECT_LT(translationError(a.prior.T, Ta), 0.02);
    // The coupled T-step gives the weak face its body's motion, not the prior's.
    EXPECT_LT(translationError(r.planes[3].T, Ta), 0.02);
  }
  // With no data at all (no keypoints, no associated plane) it is unknown: every neighbour's
  // motion explains it equally (f = 0), so it joins neither and is a body of its own, flagged.
  Scene s = boxScene(kCamera, Ta, kCamera, 9);
  s.obs[3].pairs.clear();
  s.obs[3].plane_term.reset();
  s.obs[3].prev_plane = -1;
  s.obs[3].status = classifyObservation(s.obs[3], {});
  ASSERT_EQ(s.obs[3].status, PlaneMotionStatus::kUnknown);
  const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
  EXPECT_NE(r.body_of_plane[0], r.body_of_plane[2]);
  const RigidBody& alone = r.bodies[r.body_of_plane[3]];
  EXPECT_EQ(alone.planes, std::vector<int>{3});
  EXPECT_FALSE(alone.prior.reliable);
  EXPECT_EQ(alone.prior.keypoints, 0);
  // Its prior is the weak prior (identity without a camera motion prior), with its variance.
  EXPECT_LT(alone.prior.T.translation().norm(), 1e-6);
  EXPECT_NEAR(std::sqrt(alone.prior.covariance(0, 0)), 0.05, 1e-3);
}

TEST(Multimotion, ACameraMotionPriorFillsPlanesWithoutData) {
  // An isolated plane with neither keypoints nor an associated previous plane: its motion and
  // its body's prior are the camera motion prior (assumed static), flagged unreliable; the
  // measured bodies do not depend on the prior.
  const SE3 Ta = bodyMotion(kCamera, kBoxA, 0.0, Vec3(0.03, 0, 0));
  Scene s = boxScene(kCamera, Ta, kCamera, 81);
  PlaneObservation bare;
  bare.plane = 6;
  s.obs.push_back(bare);
  s.graph.nodes = 7;
  const MultimotionResult with = segmentMultimotion(s.obs, s.graph, {}, kCamera);
  const MultimotionResult without = segmentMultimotion(s.obs, s.graph);
  ASSERT_EQ(with.planes[6].status, PlaneMotionStatus::kUnknown);
  EXPECT_LT(translationError(with.planes[6].T, kCamera), 1e-9);
  const RigidBody& b = with.bodies[with.body_of_plane[6]];
  EXPECT_EQ(b.planes, std::vector<int>{6});
  EXPECT_FALSE(b.prior.reliable);
  EXPECT_LT(translationError(b.prior.T, kCamera), 1e-9);
  EXPECT_LT(translationError(without.bodies[without.body_of_plane[6]].prior.T, SE3()), 1e-9);
  EXPECT_EQ(with.body_of_plane, without.body_of_plane);
  for (int i : {0, 2, 4}) {
    const RigidBody& x = with.bodies[with.body_of_plane[i]];
    const RigidBody& y = without.bodies[without.body_of_plane[i]];
    EXPECT_LT(translationError(x.prior.T, y.prior.T), 1e-3);
  }
}

TEST(Multimotion, SoftAndHardScoresGiveTheSameBodies) {
  const SE3 Ta = bodyMotion(kCamera, kBoxA, 2.0, Vec3(0.02, 0, 0));
  const SE3 Tb = bodyMotion(kCamera, kBoxB, -1.0, Vec3(0, 0, 0.02));
  const Scene s = boxScene(kCamera, Ta, Tb, 51);
  MultimotionOptions hard, nearly_hard;
  hard.tau = 0.0;
  nearly_hard.tau = 1e-6;
  const MultimotionResult rs = segmentMultimotion(s.obs, s.graph);
  const MultimotionResult rh = segmentMultimotion(s.obs, s.graph, hard);
  const MultimotionResult rn = segmentMultimotion(s.obs, s.graph, nearly_hard);
  EXPECT_EQ(rs.body_of_plane, rh.body_of_plane);
  EXPECT_EQ(rs.body_of_plane, rn.body_of_plane);
  for (std::size_t e = 0; e < rs.edges.size(); ++e) {
    EXPECT_TRUE(rh.edges[e].score == 0.0 || rh.edges[e].score == 1.0);
    EXPECT_GT(rs.edges[e].score, 0.0);  // soft: never exactly 0 or 1 for f within ~100 tau
    EXPECT_NEAR(rn.edges[e].score, rh.edges[e].score, 1e-9);
  }
  for (std::size_t m = 0; m < rs.bodies.size(); ++m) {
    EXPECT_LT(translationError(rs.bodies[m].prior.T, rh.bodies[m].prior.T), 1e-3);
  }
}

TEST(Multimotion, DeterministicForAnyThreadCount) {
  // 20 planes: five copies of the box scene side by side, chained.
  std::vector<PlaneObservation> obs;
  std::vector<std::pair<int, int>> edges;
  for (int copy = 0; copy < 4; ++copy) {
    const SE3 Ta = bodyMotion(kCamera, kBoxA, 1.0 * copy, Vec3(0.01 * copy, 0, 0));
    const Scene s = boxScene(kCamera, Ta, kCamera, 60 + copy);
    const int base = static_cast<int>(obs.size());
    for (PlaneObservation o : s.obs) {
      o.plane += base;
      obs.push_back(o);
    }
    for (const auto& e : s.graph.edges) edges.emplace_back(base + e.a, base + e.b);
    if (copy > 0) edges.emplace_back(base - 6, base);  // floors of neighbouring copies
  }
  const segment::RegionGraph g = testing::graphOf(static_cast<int>(obs.size()), edges);
  const int threads = cv::getNumThreads();
  cv::setNumThreads(1);
  const MultimotionResult a = segmentMultimotion(obs, g);
  cv::setNumThreads(2);
  const MultimotionResult b = segmentMultimotion(obs, g);
  const MultimotionResult c = segmentMultimotion(obs, g);
  cv::setNumThreads(threads);
  for (const MultimotionResult* x : {&b, &c}) {
    ASSERT_EQ(a.bodies.size(), x->bodies.size());
    EXPECT_EQ(a.body_of_plane, x->body_of_plane);
    EXPECT_EQ(a.t_steps, x->t_steps);
    for (std::size_t i = 0; i < a.planes.size(); ++i) {
      EXPECT_EQ(std::memcmp(a.planes[i].T.matrix().data(), x->planes[i].T.matrix().data(),
                            16 * sizeof(double)),
                0);
    }
    for (std::size_t e = 0; e < a.edges.size(); ++e) {
      EXPECT_EQ(a.edges[e].f, x->edges[e].f);
      EXPECT_EQ(a.edges[e].score, x->edges[e].score);
    }
    for (std::size_t m = 0; m < a.bodies.size(); ++m) {
      EXPECT_EQ(a.bodies[m].prior.T.matrix(), x->bodies[m].prior.T.matrix());
      EXPECT_EQ(a.bodies[m].prior.covariance, x->bodies[m].prior.covariance);
      EXPECT_EQ(a.bodies[m].prior.inliers, x->bodies[m].prior.inliers);
    }
  }
}

TEST(Multimotion, RejectsInconsistentInputAndPrintsASummary) {
  const Scene s = boxScene(kCamera, kCamera, kCamera, 71);
  EXPECT_THROW(segmentMultimotion(s.obs, testing::graphOf(5, {})), core::ParameterError);
  segment::RegionGraph bad = s.graph;
  bad.edges.push_back({2, 9, 10, 0.0, 2.0});
  EXPECT_THROW(segmentMultimotion(s.obs, bad), core::ParameterError);
  MultimotionOptions o;
  o.merge_threshold = 1.0;
  EXPECT_THROW(segmentMultimotion(s.obs, s.graph, o), core::ParameterError);
  o = {};
  o.plane.min_matches = 2;
  EXPECT_THROW(o.validate(), core::ParameterError);
  const MultimotionResult r = segmentMultimotion(s.obs, s.graph);
  const std::string text = r.summary();
  EXPECT_NE(text.find("6 planes (6 measured"), std::string::npos) << text;
  EXPECT_NE(text.find("body 0: planes [0,1,2,3,4,5]"), std::string::npos) << text;
  EXPECT_NE(text.find("timings"), std::string::npos);
}

}  // namespace
}  // namespace tessera::motion
