// Stage 4's long baseline (plane_baseline.h, MultimotionOptions::baseline_frames) on synthetic
// frames: a floor and a box face whose keypoints carry fixed descriptors, seen by a moving
// camera with the depth-noise model's noise. Its statistic stays chi-square for planes that move
// together, grows with the baseline for a slow mover, follows the persistent plane ids (each
// plane's keypoints are matched against its own reference plane's), needs a reference two
// frames back, and is the same with and without threads.
#include "slam/motion/plane_baseline.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <string>

#include "slam/core/depth_noise.h"
#include "slam/core/error.h"
#include "slam/core/intrinsics.h"
#include "slam/motion/multimotion.h"
#include "tests/motion/chi_square.h"
#include "tests/motion/synthetic_planes.h"

namespace tessera::motion {
namespace {

using core::SE3;
using core::Vec3;

// A static floor (150 keypoints) and a 0.6 m box front (40 keypoints) 2.5 m ahead of the first
// camera, in world coordinates (= the first camera's); the box slides along world x.
struct World {
  std::vector<Vec3> floor, box;
  cv::Mat descriptors;  // one fixed random descriptor per keypoint: floor first, then box
  explicit World(std::mt19937& rng) {
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int k = 0; k < 150; ++k) floor.emplace_back(1.5 * u(rng), 0.8, 2.6 + 1.0 * u(rng));
    for (int k = 0; k < 40; ++k) box.emplace_back(0.3 + 0.3 * u(rng), 0.5 + 0.3 * u(rng), 2.5);
    descriptors.create(190, 32, CV_8U);
    std::uniform_int_distribution<int> byte(0, 255);
    for (int r = 0; r < descriptors.rows; ++r) {
      for (int c = 0; c < 32; ++c) descriptors.at<uchar>(r, c) = static_cast<uchar>(byte(rng));
    }
  }
};

segment::Plane planeIn(const Vec3& n_world, const Vec3& point_world, const SE3& camera) {
  // camera: camera-to-world; the plane in the camera frame, normal toward the camera.
  const SE3 Tcw = camera.inverse();
  segment::Plane p;
  p.normal = Tcw.rotation() * n_world;
  const Vec3 x = Tcw * point_world;
  p.d = -p.normal.dot(x);
  if (p.d < 0.0) p.normal = -p.normal, p.d = -p.d;
  p.centroid = x;
  p.pixels = 20000;
  return p;
}

// The frame seen from `camera` with the box moved by `box_shift` (world x, m).
struct Frame {
  segment::FrameSegmentation seg;
  FrameFeatures features;
};
Frame observe(const World& w, const SE3& camera, double box_shift, std::mt19937& rng) {
  const core::Intrinsics K;
  const core::DepthNoiseModel noise;
  std::normal_distribution<double> g(0.0, 1.0);
  Frame f;
  f.seg.planes = {planeIn(Vec3::UnitY(), w.floor.front(), camera),
                  planeIn(Vec3::UnitZ(), w.box.front() + Vec3(box_shift, 0, 0), camera)};
  f.seg.planes[1].pixels = 8000;
  f.seg.plane_graph = testing::graphOf(2, {{0, 1}});
  FrameFeatures& ft = f.features;
  ft.per_plane.resize(2);
  const SE3 Tcw = camera.inverse();
  auto add = [&](const Vec3& xw, int plane) {
    const Vec3 x = Tcw * xw;
    const Eigen::Vector2d uv = K.project(x);
    const core::Mat3 C = noise.pointCovariance(K, uv.x(), uv.y(), x.z());
    const Vec3 z(g(rng), g(rng), g(rng));
    ft.per_plane[static_cast<std::size_t>(plane)].push_back(static_cast<int>(ft.size()));
    ft.keypoints.emplace_back(static_cast<float>(uv.x()), static_cast<float>(uv.y()), 31.f);
    ft.points.push_back(x + Eigen::LLT<core::Mat3>(C).matrixL() * z);
    ft.covariances.push_back(C);
    ft.segment.push_back(plane);
  };
  for (const Vec3& x : w.floor) add(x, 0);
  for (const Vec3& x : w.box) add(x + Vec3(box_shift, 0, 0), 1);
  ft.descriptors = w.descriptors.clone();
  return f;
}

// A camera that drives forward ~1 cm per frame and turns a little.
SE3 step(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  return testing::motionOf(0.003 * u(rng), 0.001 * u(rng), 0.01, 0.1 * u(rng), 0.3 * u(rng),
                           0.05 * u(rng));
}

// Runs `frames` frames of a box sliding `speed` m per frame and returns the baseline statistic
// of the last frame against a reference `k` frames back.
double lastStatistic(int k, double speed, int seed, bool parallel = false,
                     PlaneBaseline::Comparison* out = nullptr) {
  std::mt19937 rng(seed);
  const World w(rng);
  PlaneBaseline baseline(k);
  SE3 camera;
  const std::vector<int> ids = {7, 9};
  for (int t = 0; t <= k; ++t) {
    const Frame f = observe(w, camera, speed * t, rng);
    if (t == k) {
      const SE3 guess = baseline.referencePose()->inverse() * camera;
      PlaneBaseline::Comparison c = baseline.compare(f.seg, f.features, ids, guess, MatchOptions{},
                                                     PlaneMotionOptions{}, parallel);
      const double d2 = c.pairs.statistic(0, 1);
      if (out) *out = std::move(c);
      return d2;
    }
    baseline.push(f.seg, f.features, ids, camera);
    camera = camera * step(rng);
  }
  return 0.0;
}

TEST(PlaneBaseline, StaysChiSquareForPlanesThatMoveTogether) {
  std::vector<double> d2;
  for (int run = 0; run < 30; ++run) {
    PlaneBaseline::Comparison c;
    d2.push_back(lastStatistic(10, 0.0, 200 + run, false, &c));
    ASSERT_EQ(c.age, 10);
    ASSERT_EQ(c.matches, 190);  // every keypoint found again by its descriptor
  }
  testing::expectChiSquare6(d2);
}

TEST(PlaneBaseline, GrowsWithTheBaselineForASlowMover) {
  // 1.5 mm per frame: about one standard deviation of the box's motion, so a pair of frames two
  // apart sees a coin toss and ten apart a clear difference (non-centrality ~k^2).
  std::vector<double> near, far;
  for (int run = 0; run < 12; ++run) {
    near.push_back(lastStatistic(2, 0.0015, 300 + run));
    far.push_back(lastStatistic(10, 0.0015, 300 + run));
  }
  std::sort(near.begin(), near.end());
  std::sort(far.begin(), far.end());
  const double near_median = near[near.size() / 2], far_median = far[far.size() / 2];
  EXPECT_LT(near_median, 23.4);
  EXPECT_GT(far_median, 60.0);
  EXPECT_GT(far.front(), 23.4);  // every run separates at lambda_2's b = 0.9 point
}

TEST(PlaneBaseline, NeedsAReferenceTwoFramesBackAndFollowsThePlaneIds) {
  std::mt19937 rng(5);
  const World w(rng);
  PlaneBaseline baseline(10);
  const Frame f0 = observe(w, SE3(), 0.0, rng);
  PlaneBaseline::Comparison c =
      baseline.compare(f0.seg, f0.features, {1, 2}, std::nullopt, {}, {}, false);
  EXPECT_EQ(c.pairs.planes(), 0);
  EXPECT_EQ(c.age, 0);
  EXPECT_EQ(baseline.referencePose(), nullptr);
  baseline.push(f0.seg, f0.features, {1, 2}, SE3());
  c = baseline.compare(f0.seg, f0.features, {1, 2}, std::nullopt, {}, {}, false);
  EXPECT_EQ(c.pairs.planes(), 0);  // one frame back is the consecutive pair's test
  const SE3 camera = step(rng);
  const Frame f1 = observe(w, camera, 0.05, rng);
  baseline.push(f1.seg, f1.features, {1, 2}, camera);
  ASSERT_NE(baseline.referencePose(), nullptr);
  const Frame f2 = observe(w, camera * step(rng), 0.10, rng);
  const SE3 guess = baseline.referencePose()->inverse() * camera;
  c = baseline.compare(f2.seg, f2.features, {1, 2}, guess, {}, {}, false);
  EXPECT_EQ(c.age, 2);
  ASSERT_EQ(c.pairs.planes(), 2);
  const double d2 = c.pairs.statistic(0, 1);
  EXPECT_GT(d2, 100.0);  // 10 cm over two frames
  // The same frame with its planes (and features) in the other order, ids swapped with them.
  Frame swapped = f2;
  std::swap(swapped.seg.planes[0], swapped.seg.planes[1]);
  for (int& s : swapped.features.segment) s = 1 - s;
  std::swap(swapped.features.per_plane[0], swapped.features.per_plane[1]);
  const double d2_swapped =
      baseline.compare(swapped.seg, swapped.features, {2, 1}, guess, {}, {}, false)
          .pairs.statistic(1, 0);
  EXPECT_NEAR(d2_swapped, d2, 1e-6 * d2);
  // Ids the reference never had: no reference plane, so no keypoints to match (each plane is
  // matched against its own reference plane only) and no evidence.
  const PlaneBaseline::Comparison fresh =
      baseline.compare(f2.seg, f2.features, {5, 6}, guess, {}, {}, false);
  EXPECT_EQ(fresh.pairs.planes(), 2);
  EXPECT_EQ(fresh.matches, 0);
  EXPECT_EQ(fresh.pairs.statistic(0, 1), 0.0);
  // One plane kept: its keypoints are matched, the other's are not.
  const PlaneBaseline::Comparison half =
      baseline.compare(f2.seg, f2.features, {1, 6}, guess, {}, {}, false);
  EXPECT_EQ(half.matches, 150);
  EXPECT_EQ(half.pairs.statistic(0, 1), 0.0);
  baseline.clear();
  EXPECT_EQ(baseline.size(), 0);
  EXPECT_EQ(baseline.compare(f2.seg, f2.features, {1, 2}, guess, {}, {}, false).pairs.planes(), 0);
}

TEST(PlaneBaseline, IsTheSameWithThreadsAndRejectsBadInput) {
  const double serial = lastStatistic(6, 0.001, 11, false);
  const double threaded = lastStatistic(6, 0.001, 11, true);
  EXPECT_EQ(serial, threaded);  // bitwise
  EXPECT_THROW(PlaneBaseline(1), core::ParameterError);
  std::mt19937 rng(1);
  const World w(rng);
  const Frame f = observe(w, SE3(), 0.0, rng);
  PlaneBaseline b(3);
  EXPECT_THROW(b.push(f.seg, f.features, {1}, SE3()), core::ParameterError);
  b.push(f.seg, f.features, {1, 2}, SE3());
  b.push(f.seg, f.features, {1, 2}, SE3());
  EXPECT_THROW(b.compare(f.seg, f.features, {1, 2, 3}, std::nullopt, {}, {}, false),
               core::ParameterError);
  MultimotionOptions bad;
  bad.baseline_frames = 1;
  EXPECT_THROW(bad.validate(), core::ParameterError);
}

TEST(PlaneBaseline, RaisesTheEdgeScoresOfSegmentMultimotion) {
  // The consecutive pair of a slow mover merges; the baseline keeps the two apart.
  std::mt19937 rng(21);
  const World w(rng);
  PlaneBaseline baseline(10);
  SE3 camera;
  const std::vector<int> ids = {0, 1};
  Frame prev;
  MultimotionOptions o;
  o.parallel = false;
  o.history_decay = 0.0;  // the per-frame test alone, then with the baseline
  for (int t = 0; t <= 10; ++t) {
    const Frame f = observe(w, camera, 0.002 * t, rng);
    if (t == 10) {
      const SE3 guess = baseline.referencePose()->inverse() * camera;
      const PlaneBaseline::Comparison c =
          baseline.compare(f.seg, f.features, ids, guess, {}, o.plane, false);
      const std::vector<KeypointMatch> matches = matchFeatures(prev.features, f.features, {});
      PlaneAssociation assoc;
      assoc.prev_of_cur = {0, 1};
      assoc.jaccard = {1.0, 1.0};
      const MultimotionResult alone =
          segmentMultimotion(prev.seg, f.seg, prev.features, f.features, matches, assoc, o);
      const MultimotionResult with = segmentMultimotion(
          prev.seg, f.seg, prev.features, f.features, matches, assoc, o, {}, {}, nullptr, &c.pairs);
      ASSERT_EQ(alone.edges.size(), 1u);
      EXPECT_GE(with.edges[0].f, c.pairs.statistic(0, 1));
      EXPECT_GE(with.edges[0].f, alone.edges[0].f);
      EXPECT_EQ(alone.bodies.size(), 1u) << "f " << alone.edges[0].f;
      EXPECT_EQ(with.bodies.size(), 2u) << "f " << with.edges[0].f;
      // A baseline over other planes than the observations is refused, before any solve.
      const std::vector<PlaneObservation> three(3);
      try {
        segmentMultimotion(three, testing::graphOf(3, {}), o, {}, nullptr, &c.pairs);
        ADD_FAILURE() << "no error for a baseline of 2 planes and 3 observations";
      } catch (const core::ParameterError& e) {
        EXPECT_NE(std::string(e.what()).find("baseline has 2 planes for 3 observations"),
                  std::string::npos)
            << e.what();
      }
      return;
    }
    baseline.push(f.seg, f.features, ids, camera);
    prev = f;
    camera = camera * step(rng);
  }
}

}  // namespace
}  // namespace tessera::motion
