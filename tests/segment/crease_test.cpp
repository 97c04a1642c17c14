// The refinement's crease rule: a pixel within the distance test of two planes that meet at an
// edge goes to the surface its ray shows (concave: the plane met first; convex: the one met
// last), decided by geometry instead of by which plane the noisy depth happens to be nearer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "slam/segment/crease_borders.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_extractor.h"
#include "slam/segment/plane_refinement.h"
#include "tests/segment/plane_metrics.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

constexpr float kCos20 = 0.9396926f;

// Camera frame: x right, y down, z forward; normals toward the camera (the origin).
RegionPlane floorAt(float height) { return {0.0f, -1.0f, 0.0f, height}; }  // y = height
RegionPlane wallAt(float z) { return {0.0f, 0.0f, -1.0f, z}; }             // z = const

// The refinement's two steps: the pair's kind (once per block), then the pixel's ray.
int creaseWinner(const RegionPlane& a, const RegionPlane& b, const cv::Vec3f& centroid_a,
                 const cv::Vec3f& centroid_b, const cv::Vec3f& x, float max_cos) {
  return visibleAtCrease(a, b, creaseBetween(a, b, centroid_a, centroid_b, max_cos), x);
}

TEST(CreaseWinner, ConcaveCreaseShowsThePlaneTheRayMeetsFirst) {
  // A desk front (z = 2) standing on the floor (y = 1, i.e. 1 m below the camera).
  const RegionPlane floor = floorAt(1.0f), desk = wallAt(2.0f);
  const cv::Vec3f floor_c(0.0f, 1.0f, 1.5f), desk_c(0.0f, 0.7f, 2.0f);
  EXPECT_EQ(creaseBetween(floor, desk, floor_c, desk_c, kCos20), Crease::kConcave);
  // A point 3 mm up the desk's foot, measured 8 mm short (noise along the ray): it is nearer the
  // floor plane (7 mm) than the desk (8 mm), but its ray meets the desk first.
  const cv::Vec3f on_desk = cv::Vec3f(0.1f, 0.997f, 2.0f) * 0.996f;
  ASSERT_LT(
      std::abs(floor.nx * on_desk[0] + floor.ny * on_desk[1] + floor.nz * on_desk[2] + floor.d),
      std::abs(desk.nx * on_desk[0] + desk.ny * on_desk[1] + desk.nz * on_desk[2] + desk.d));
  EXPECT_EQ(creaseWinner(floor, desk, floor_c, desk_c, on_desk, kCos20), 1);
  EXPECT_EQ(creaseWinner(desk, floor, desk_c, floor_c, on_desk, kCos20), 0) << "symmetric";
  // A floor point 1 cm in front of the desk: the ray meets the floor first.
  const cv::Vec3f on_floor(0.1f, 1.0f, 1.99f);
  EXPECT_EQ(creaseWinner(floor, desk, floor_c, desk_c, on_floor, kCos20), 0);
}

TEST(CreaseWinner, ConvexCreaseShowsThePlaneTheRayMeetsLast) {
  // A box to the camera's left, x in [-1, -0.3], z in [2, 3]: its front face (z = 2) and its
  // right side (x = -0.3, seen from the camera at x = 0).
  const RegionPlane front = wallAt(2.0f);
  const RegionPlane side{1.0f, 0.0f, 0.0f, 0.3f};
  const cv::Vec3f front_c(-0.65f, 0.0f, 2.0f), side_c(-0.3f, 0.0f, 2.5f);
  EXPECT_EQ(creaseBetween(front, side, front_c, side_c, kCos20), Crease::kConvex);
  // Each centroid is behind the other's plane.
  const cv::Vec3f on_side(-0.3f, 0.0f, 2.01f), on_front(-0.31f, 0.0f, 2.0f);
  EXPECT_EQ(creaseWinner(front, side, front_c, side_c, on_side, kCos20), 1);
  EXPECT_EQ(creaseWinner(front, side, front_c, side_c, on_front, kCos20), 0);
}

TEST(CreaseWinner, UndecidedForParallelPlanesOcclusionsAndPlanesSeenFromBehind) {
  const RegionPlane a = wallAt(2.0f), b = wallAt(2.01f);
  const cv::Vec3f x(0.0f, 0.0f, 2.005f);
  EXPECT_EQ(creaseWinner(a, b, {0, 0, 2.0f}, {0.5f, 0, 2.01f}, x, kCos20), -1) << "parallel";
  EXPECT_EQ(creaseBetween(a, b, {0, 0, 2.0f}, {0.5f, 0, 2.01f}, kCos20), Crease::kNone);
  // Twisted by 15 deg: still within the 20 deg of "no crease".
  const float c = std::cos(0.2618f), s = std::sin(0.2618f);
  const RegionPlane twisted{s, 0.0f, -c, 2.0f};
  EXPECT_EQ(creaseWinner(a, twisted, {0, 0, 2.0f}, {0.5f, 0, 2.1f}, x, kCos20), -1);
  // A wall and the floor where one centroid is in front of the other's plane and the other
  // behind: an occlusion boundary, not a crease.
  const RegionPlane floor = floorAt(1.0f), wall = wallAt(2.0f);
  EXPECT_EQ(creaseWinner(floor, wall, {0, 1.0f, 3.0f}, {0, 0.5f, 2.0f}, {0, 0.99f, 2.0f}, kCos20),
            -1);
  EXPECT_EQ(creaseBetween(floor, wall, {0, 1.0f, 3.0f}, {0, 0.5f, 2.0f}, kCos20), Crease::kNone);
  // A plane facing away from the ray (n . x >= 0).
  const RegionPlane away{0.0f, 0.0f, 1.0f, -2.0f};
  EXPECT_EQ(creaseWinner(floor, away, {0, 1.0f, 1.5f}, {0, 0.5f, 2.0f}, {0, 0.99f, 2.0f}, kCos20),
            -1);
}

// On the ray-cast scenes with Kinect-like noise the rule takes pixels off the wrong side of the
// creases (a room corner, a box on the floor) without losing a face or a normal.
// The scene rendered with Kinect-like noise (seed, holes as given), segmented with `on` and
// with `off`, both scored against its faces and creases.
struct OnOffScores {
  testing::PlaneScores on, off;
};
OnOffScores scoreOnAndOff(const testing::Scene& scene, std::uint32_t seed, int holes,
                          const SegmentOptions& on, const SegmentOptions& off) {
  const core::Intrinsics K;  // VGA
  testing::Rendering r = testing::render(scene, K);
  testing::KinectNoise noise;
  noise.seed = seed;
  noise.holes = holes;
  testing::degrade(r, noise);
  const PlaneExtraction a = extractPlanes(r.depth, K, on);
  const PlaneExtraction b = extractPlanes(r.depth, K, off);
  return {testing::scorePlanes(r, scene.creases, a.labels, a.planes, 3000),
          testing::scorePlanes(r, scene.creases, b.labels, b.planes, 3000)};
}

TEST(CreaseRefinement, FewerPixelsOnTheWrongSideOfCreases) {
  int with = 0, without = 0;
  for (testing::Scene (*make)() : {testing::roomCorner, testing::boxOnFloor}) {
    for (std::uint32_t seed = 1; seed <= 4; ++seed) {
      const testing::Scene scene = make();
      SegmentOptions on, off;
      off.refine_crease_min_angle_deg = 0.0;
      const OnOffScores scores = scoreOnAndOff(scene, seed, testing::KinectNoise{}.holes, on, off);
      const testing::PlaneScores& sa = scores.on;
      const testing::PlaneScores& sb = scores.off;
      SCOPED_TRACE(scene.name + " seed " + std::to_string(seed) + ": " + sa.describe());
      EXPECT_GE(sa.recall, sb.recall);
      EXPECT_GE(sa.precision, 0.95);
      EXPECT_LT(sa.max_normal_error_deg, 1.5);
      with += sa.crease_pixels;
      without += sb.crease_pixels;
    }
  }
  std::printf("pixels on the wrong side of a crease: %d with the rule, %d without\n", with,
              without);
  EXPECT_LT(with, 0.85 * without);
}

// A room corner 4.2 m away at the image's left border (sitting's frames 107-116): the side wall
// is a strip of ~20 columns seen at 60-70 deg, the back wall faces the camera, and at 4 m the
// depth is disparity terraces 5-6 cm apart. Blocks across or beside the corner fail the MSE
// test, so the back wall is no refinement candidate there, and the strip of it between the
// corner and its first accepted block goes to the side wall's plane (within the ~7 cm distance
// tolerance; the tangents straddle the corner). The crease sweep gives those pixels back.
testing::Scene farCornerAtTheBorder() {
  testing::Scene s;
  s.name = "far corner at the border";
  s.faces.push_back({core::Vec3(-2.4, -1.6, 4.2), core::Vec3(4.6, 0, 0), core::Vec3(0, 2.6, 0)});
  s.faces.push_back({core::Vec3(-2.4, -1.6, 0.5), core::Vec3(0, 0, 3.7), core::Vec3(0, 2.6, 0)});
  s.faces.push_back({core::Vec3(-2.4, 1.0, 0.5), core::Vec3(4.6, 0, 0), core::Vec3(0, 0, 3.7)});
  s.creases = {{0, 1}, {0, 2}, {1, 2}};
  return s;
}

// Measured (seeds 1-4): the worst share of a plane on the second face of a crease 0.035-0.040
// -> 0.022-0.024, the side wall's IoU 0.90-0.91 -> 0.94; its normal error 3.9-4.3 -> 4.5-4.9
// deg, because the back-wall pixels it loses had pinned the far end of a strip of disparity
// terraces (the same cost as on sitting's grazing walls, docs/segment.md "Session 28").
TEST(CreaseSweep, GivesAFarCornersBackWallStripBackToItsPlane) {
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    SegmentOptions on, off;
    off.refine_crease_sweep = false;
    ASSERT_TRUE(on.refine_crease_sweep);  // the default
    const OnOffScores scores = scoreOnAndOff(farCornerAtTheBorder(), seed, 0, on, off);
    const testing::PlaneScores& sa = scores.on;
    const testing::PlaneScores& sb = scores.off;
    SCOPED_TRACE("seed " + std::to_string(seed) + ": with " + sa.describe() + "; without " +
                 sb.describe());
    EXPECT_EQ(sa.recall, 1.0);
    EXPECT_EQ(sa.precision, 1.0);
    EXPECT_LT(sa.worst_crease_share, 0.75 * sb.worst_crease_share);
    EXPECT_LT(sa.crease_pixels, sb.crease_pixels);
    ASSERT_EQ(sa.faces.size(), sb.faces.size());
    for (std::size_t f = 0; f < sa.faces.size(); ++f) EXPECT_GE(sa.faces[f].iou, sb.faces[f].iou);
    EXPECT_LT(sa.max_normal_error_deg, 6.0);
  }
}

// The sweep alone, on exact labels: the noise-free far corner labelled by its faces, except a
// strip of the back wall 6 px wide beside the corner, given to the side wall (what the
// refinement does on sitting). The reference planes and moments are the faces'. Every pixel of
// the strip goes back, nothing else moves, and the moments follow the labels; a receiving plane
// below min_plane_pixels takes nothing.
TEST(CreaseSweep, MovesExactlyTheMisassignedStripAndFeedsNoRegionBelowThePlaneSize) {
  const core::Intrinsics K;  // VGA
  const testing::Scene scene = farCornerAtTheBorder();
  const testing::Rendering r = testing::render(scene, K);
  const OrganizedCloud cloud = backProjectDepth(r.depth, K);
  RefinedLabels truth;
  truth.labels = r.face_ids.clone();
  for (std::size_t f = 0; f < r.normals.size(); ++f) {
    truth.planes.push_back(
        {static_cast<float>(r.normals[f].x()), static_cast<float>(r.normals[f].y()),
         static_cast<float>(r.normals[f].z()), static_cast<float>(r.offsets[f])});
  }
  auto momentsOf = [&](const cv::Mat& labels) {
    std::vector<PlaneMoments> m(truth.planes.size());
    for (int v = 0; v < labels.rows; ++v) {
      for (int u = 0; u < labels.cols; ++u) {
        const int k = labels.at<int>(v, u);
        const cv::Vec3f& x = cloud.xyz.at<cv::Vec3f>(v, u);
        if (k >= 0) m[static_cast<std::size_t>(k)].add(x[0], x[1], x[2]);
      }
    }
    return m;
  };
  RefinedLabels wrong = truth;
  wrong.labels = truth.labels.clone();
  int strip = 0;
  for (int v = 0; v < wrong.labels.rows; ++v) {
    int* l = wrong.labels.ptr<int>(v);
    for (int u = 1; u < wrong.labels.cols; ++u) {
      if (l[u - 1] != 1 || l[u] != 0) continue;  // the corner: side wall (1), then back wall (0)
      for (int k = u; k < std::min(u + 6, wrong.labels.cols) && l[k] == 0; ++k, ++strip) l[k] = 1;
      break;
    }
  }
  wrong.moments = momentsOf(wrong.labels);
  ASSERT_GT(strip, 1000);

  SegmentOptions o;
  RefinedLabels fixed = wrong;
  fixed.labels = wrong.labels.clone();
  EXPECT_EQ(sweepCreaseBorders(cloud, fixed, o), strip);
  // Nothing outside the strip moves, and every strip pixel leaves the side wall; all but the
  // few at the three planes' corner go to the back wall. Those 4 (row 364, where the strip meets
  // the floor) go to the floor: the pair test sees only the side wall and the floor there, the
  // floor's seed reaches them before the back wall's wavefront does, and the floor is within
  // its distance tolerance. A limitation of the pairwise rule: 4 of the strip's ~2 200 pixels.
  int to_back = 0, to_floor = 0;
  for (int v = 0; v < fixed.labels.rows; ++v) {
    for (int u = 0; u < fixed.labels.cols; ++u) {
      const int now = fixed.labels.at<int>(v, u);
      if (wrong.labels.at<int>(v, u) == truth.labels.at<int>(v, u)) {
        EXPECT_EQ(now, truth.labels.at<int>(v, u)) << u << ", " << v;
        continue;
      }
      to_back += now == 0;
      to_floor += now == 2;
    }
  }
  EXPECT_EQ(to_back + to_floor, strip);
  EXPECT_LE(to_floor, 8);
  const std::vector<PlaneMoments> expected = momentsOf(fixed.labels);
  for (std::size_t k = 0; k < expected.size(); ++k) {
    EXPECT_EQ(fixed.moments[k].n, expected[k].n);
    EXPECT_NEAR(fixed.moments[k].sz, expected[k].sz, 1e-6 * expected[k].sz);
    EXPECT_NEAR(fixed.moments[k].szz, expected[k].szz, 1e-6 * expected[k].szz);
  }

  // The back wall (about 187 000 px) below the plane size: it may not take the strip back.
  o.min_plane_pixels = 200000;
  RefinedLabels kept = wrong;
  kept.labels = wrong.labels.clone();
  EXPECT_EQ(sweepCreaseBorders(cloud, kept, o), 0);
  EXPECT_EQ(cv::countNonZero(kept.labels != wrong.labels), 0);
  o = SegmentOptions{};
  o.refine_crease_sweep = false;
  EXPECT_EQ(sweepCreaseBorders(cloud, kept, o), 0);
}

}  // namespace
}  // namespace tessera::segment
