// The flatness check of extracted planes (plane_flatness.h): the quadric fit measures a
// cylinder's curvature, a torso-sized cylinder does not survive as a plane while the wall behind
// it and the flat faces of the analytic scenes do, and the measurement is the same bits for any
// thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "slam/segment/plane_extractor.h"
#include "slam/segment/plane_flatness.h"
#include "tests/segment/plane_metrics.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

using testing::Rendering;

core::Intrinsics vga() { return core::Intrinsics{}; }

SegmentOptions withoutFlatness() {
  SegmentOptions o;
  o.flat_max_curvature = 0.0;
  return o;
}

// Pixels of face `face` held by each plane, and the face's total.
std::vector<int> pixelsOnPlanes(const Rendering& r, const PlaneExtraction& pe, int face,
                                int& total) {
  std::vector<int> on(pe.planes.size(), 0);
  total = 0;
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = 0; u < r.depth.cols; ++u) {
      if (r.face_ids.at<int>(v, u) != face || r.depth.at<float>(v, u) <= 0.0f) continue;
      ++total;
      if (const int l = pe.labels.at<int>(v, u); l >= 0) ++on[l];
    }
  }
  return on;
}

TEST(PlaneFlatness, MeasuresTheCurvatureOfACylinderAndNoneOfAWall) {
  // Noise-free, flatness off: PEAC makes planes of cylinder strips; the quadric of the largest
  // strip must see the cylinder's curvature 1 / r (its axis is vertical, the strip's long axis
  // too, so the curvature lies across the strip), the wall's must be ~0.
  const double radius = 0.25;
  const Rendering r = testing::cylinderScene(radius, 2.0);
  const OrganizedCloud cloud = backProjectDepth(r.depth, vga(), false);
  const PlaneExtraction pe = extractPlanes(cloud, withoutFlatness());
  const std::vector<PlaneBulge> b = measurePlaneBulges(cloud, pe.labels, pe.planes, 1, false);
  int cyl_total = 0, wall_total = 0;
  const std::vector<int> cyl = pixelsOnPlanes(r, pe, 0, cyl_total);
  const std::vector<int> wall = pixelsOnPlanes(r, pe, 1, wall_total);
  const auto cyl_plane = std::max_element(cyl.begin(), cyl.end()) - cyl.begin();
  const auto wall_plane = std::max_element(wall.begin(), wall.end()) - wall.begin();
  ASSERT_GT(cyl[cyl_plane], 3000) << "a strip of the cylinder is a plane without the check";
  ASSERT_GT(wall[wall_plane], 0.8 * wall_total);
  EXPECT_NEAR(b[cyl_plane].curvature, 1.0 / radius, 0.1 / radius);
  EXPECT_GT(b[cyl_plane].bulge, 0.001);
  EXPECT_LT(b[wall_plane].curvature, 0.01);
  EXPECT_LT(b[wall_plane].bulge, 1e-4);
}

TEST(PlaneFlatness, ATorsoSizedCylinderIsNoPlaneTheWallIs) {
  for (const double radius : {0.15, 0.25}) {
    for (const std::uint32_t seed : {1u, 2u}) {
      Rendering r = testing::cylinderScene(radius, 2.0);
      testing::KinectNoise noise;
      noise.seed = seed;
      noise.holes = 0;
      testing::degrade(r, noise);
      const PlaneExtraction pe = extractPlanes(r.depth, vga());
      int cyl_total = 0, wall_total = 0;
      const std::vector<int> cyl = pixelsOnPlanes(r, pe, 0, cyl_total);
      const std::vector<int> wall = pixelsOnPlanes(r, pe, 1, wall_total);
      ASSERT_GT(cyl_total, 10000);
      int on_planes = 0;
      for (int n : cyl) on_planes += n;
      // Without the check 42-44 % of it sits in a single plane (merge_excess_test.cpp).
      EXPECT_LT(on_planes, 0.1 * cyl_total) << "radius " << radius << ", seed " << seed;
      EXPECT_GT(*std::max_element(wall.begin(), wall.end()), 0.8 * wall_total)
          << "radius " << radius << ", seed " << seed;
    }
  }
}

TEST(PlaneFlatness, KeepsEveryFlatFaceOfTheAnalyticScenes) {
  // Kinect noise and disparity quantisation at 1-4 m are not curvature: the check drops no plane.
  for (auto make : {testing::roomCorner, testing::boxOnFloor, testing::twoParallelPlanes,
                    testing::tiltedPlane}) {
    for (const std::uint32_t seed : {1u, 2u, 3u}) {
      const testing::Scene scene = make();
      Rendering r = testing::render(scene, vga());
      testing::KinectNoise noise;
      noise.seed = seed;
      testing::degrade(r, noise);
      const PlaneExtraction with = extractPlanes(r.depth, vga());
      const PlaneExtraction without = extractPlanes(r.depth, vga(), withoutFlatness());
      EXPECT_EQ(with.planes.size(), without.planes.size()) << scene.name << ", seed " << seed;
      EXPECT_EQ(with.planar_pixels, without.planar_pixels) << scene.name << ", seed " << seed;
    }
  }
}

TEST(PlaneFlatness, SameBitsForAnyThreadCount) {
  Rendering r = testing::cylinderScene(0.2, 1.8);
  testing::degrade(r);
  const OrganizedCloud cloud = backProjectDepth(r.depth, vga(), false);
  const PlaneExtraction pe = extractPlanes(cloud, withoutFlatness());
  ASSERT_FALSE(pe.planes.empty());
  const std::vector<PlaneBulge> serial = measurePlaneBulges(cloud, pe.labels, pe.planes, 2, false);
  const std::vector<PlaneBulge> parallel = measurePlaneBulges(cloud, pe.labels, pe.planes, 2, true);
  ASSERT_EQ(serial.size(), parallel.size());
  for (std::size_t k = 0; k < serial.size(); ++k) {
    EXPECT_EQ(serial[k].curvature, parallel[k].curvature) << k;
    EXPECT_EQ(serial[k].bulge, parallel[k].bulge) << k;
    EXPECT_EQ(serial[k].samples, parallel[k].samples) << k;
  }
}

}  // namespace
}  // namespace tessera::segment
