// The excess-residual test of block merging (SegmentOptions::merge_excess_*): a curved surface
// (a torso-sized cylinder) does not become one large plane, and a flat surface cut into two
// rectangles is still one plane. Faces twisted by 2-3 deg are NOT separated by it: real Kinect
// planes differ more than that between their parts (docs/segment.md).
#include <gtest/gtest.h>

#include <cmath>

#include "slam/segment/plane_extractor.h"
#include "tests/segment/plane_metrics.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

using testing::Rendering;
using testing::Scene;

core::Intrinsics vga() { return core::Intrinsics{}; }

// Two stacked box fronts, 1.2 m wide and 0.55 m high, `distance` metres ahead of a camera at
// their joint's height; the upper one turned by `twist_deg` about its vertical centre line and
// moved `step` metres toward the camera (the presets' stacks: 1.5-3 deg, 1-3 cm). A wall 1.2 m
// behind fills the rest of the view.
Scene twistedStack(double distance, double twist_deg, double step) {
  Scene s;
  s.name = "stack at " + std::to_string(distance) + " m twisted by " + std::to_string(twist_deg);
  const double a = twist_deg * M_PI / 180.0;
  const core::Vec3 across(1.2, 0, 0), down(0, 0.55, 0);
  s.faces.push_back({core::Vec3(-0.6, 0.0, distance), across, down});  // 0 lower front
  const core::Vec3 twisted(1.2 * std::cos(a), 0, 1.2 * std::sin(a));
  const core::Vec3 centre(0, -0.275, distance - step);
  s.faces.push_back({centre - 0.5 * twisted - 0.5 * down, twisted, down});  // 1 upper front
  s.faces.push_back(
      {core::Vec3(-4, -2, distance + 1.2), core::Vec3(8, 0, 0), core::Vec3(0, 4, 0)});  // 2 wall
  return s;
}

// The excess test switched on (its defaults with merge_excess_noise_k = 3; off by default,
// docs/segment.md says why).
SegmentOptions withExcessTest() {
  SegmentOptions o;
  o.merge_excess_noise_k = 3.0;
  o.flat_max_curvature = 0.0;  // what the merge test alone does
  return o;
}

TEST(MergeExcess, FlatSurfaceInTwoRectanglesIsOnePlane) {
  // The same stack without twist or step: one flat front, which the excess test must not cut
  // along the joint (only noise separates the halves).
  for (double distance : {1.5, 2.5, 3.0}) {
    const Scene scene = twistedStack(distance, 0.0, 0.0);
    Rendering r = testing::render(scene, vga());
    testing::degrade(r);
    const PlaneExtraction pe = extractPlanes(r.depth, vga(), withExcessTest());
    int both = 0, on_plane = 0;
    std::vector<int> front_pixels(pe.planes.size(), 0);
    for (int v = 0; v < r.depth.rows; ++v) {
      for (int u = 0; u < r.depth.cols; ++u) {
        const int f = r.face_ids.at<int>(v, u), l = pe.labels.at<int>(v, u);
        if (f != 0 && f != 1) continue;
        ++both;
        if (l >= 0) ++front_pixels[l];
      }
    }
    for (int n : front_pixels) on_plane = std::max(on_plane, n);
    EXPECT_GT(on_plane, 0.9 * both) << distance << " m: one plane holds the flat front";
  }
}

TEST(MergeExcess, CurvedSurfaceIsNotOnePlane) {
  // Without the test (PEAC's merging, and the flatness check off: it would drop the plane
  // afterwards, plane_flatness_test.cpp) the wider cylinder is one plane: the test is what acts.
  {
    Rendering r = testing::cylinderScene(0.25, 2.0);
    testing::KinectNoise noise;
    noise.holes = 0;
    testing::degrade(r, noise);
    SegmentOptions peac;
    peac.flat_max_curvature = 0.0;
    const PlaneExtraction pe = extractPlanes(r.depth, vga(), peac);
    int cylinder = 0, largest = 0;
    std::vector<int> on(pe.planes.size(), 0);
    for (int v = 0; v < r.depth.rows; ++v) {
      for (int u = 0; u < r.depth.cols; ++u) {
        if (r.face_ids.at<int>(v, u) != 0) continue;
        ++cylinder;
        if (const int l = pe.labels.at<int>(v, u); l >= 0) largest = std::max(largest, ++on[l]);
      }
    }
    EXPECT_GE(largest, 0.4 * cylinder) << "PEAC alone takes much of the cylinder for a plane";
  }
  for (double radius : {0.25}) {
    for (std::uint32_t seed : {1u, 2u}) {
      Rendering r = testing::cylinderScene(radius, 2.0);
      testing::KinectNoise noise;
      noise.seed = seed;
      noise.holes = 0;
      testing::degrade(r, noise);
      const PlaneExtraction pe = extractPlanes(r.depth, vga(), withExcessTest());
      int cylinder = 0;
      std::vector<int> on(pe.planes.size(), 0);
      for (int v = 0; v < r.depth.rows; ++v) {
        for (int u = 0; u < r.depth.cols; ++u) {
          if (r.face_ids.at<int>(v, u) != 0) continue;
          ++cylinder;
          if (const int l = pe.labels.at<int>(v, u); l >= 0) ++on[l];
        }
      }
      ASSERT_GT(cylinder, 10000);
      for (std::size_t i = 0; i < pe.planes.size(); ++i) {
        // PEAC alone puts 44 % of it into one plane, the test cuts it into strips of <= 27 %. (It
        // does not remove them: a 0.15 m radius still gives strips of 42 %, flat within the noise.)
        EXPECT_LT(on[i], 0.3 * cylinder)
            << "radius " << radius << ", seed " << seed << ": plane " << i << " has " << on[i]
            << " of " << cylinder << " cylinder pixels";
      }
    }
  }
}

}  // namespace
}  // namespace tessera::segment
