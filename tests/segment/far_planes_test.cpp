// Planes at the far end of a Kinect's range (SegmentOptions::merge_angle_min_conditioning): at
// 4 m a 10x10 block spans 8 cm while noise and disparity quantisation spread its depths by
// 2-3 cm, so block normals are random and PEAC's 60 deg normal test between two blocks refuses
// most merges. With the test restricted to determined normals a box face at 4 m is one plane.
// (At 3.5-3.9 m PEAC's block-graph init angle, 80-86 deg there, still cuts some faces: kept,
// docs/segment.md.)
#include <gtest/gtest.h>

#include "slam/segment/plane_extractor.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

using testing::Rendering;
using testing::Scene;

// A fronto-parallel box face, `size` metres square, centred `distance` metres ahead; nothing
// else in view (no depth elsewhere).
Scene farFace(double distance, double size) {
  Scene s;
  s.name = "face at " + std::to_string(distance) + " m";
  s.faces.push_back({core::Vec3(-size / 2, -size / 2, distance), core::Vec3(size, 0, 0),
                     core::Vec3(0, size, 0)});
  return s;
}

// Share of the face's valid pixels held by its largest plane.
double largestPlaneShare(const Rendering& r, const PlaneExtraction& pe) {
  std::vector<int> on(pe.planes.size(), 0);
  int total = 0;
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = 0; u < r.depth.cols; ++u) {
      if (r.face_ids.at<int>(v, u) != 0 || r.depth.at<float>(v, u) <= 0.0f) continue;
      ++total;
      if (const int l = pe.labels.at<int>(v, u); l >= 0) ++on[l];
    }
  }
  const int best = on.empty() ? 0 : *std::max_element(on.begin(), on.end());
  return total > 0 ? static_cast<double>(best) / total : 0.0;
}

TEST(FarPlanes, ABoxFaceAtFourMetresIsOnePlane) {
  const core::Intrinsics K;
  SegmentOptions peac;
  peac.merge_angle_min_conditioning = 0.0;
  double peac_worst = 1.0;
  for (const double distance : {4.0, 4.2}) {
    for (const std::uint32_t seed : {1u, 2u, 3u}) {
      Rendering r = testing::render(farFace(distance, 0.7), K);
      testing::KinectNoise noise;
      noise.seed = seed;
      noise.holes = 0;
      testing::degrade(r, noise);
      const double ours = largestPlaneShare(r, extractPlanes(r.depth, K));
      const double theirs = largestPlaneShare(r, extractPlanes(r.depth, K, peac));
      EXPECT_GT(ours, 0.85) << distance << " m, seed " << seed << " (PEAC's test: " << theirs
                            << ")";
      peac_worst = std::min(peac_worst, theirs);
    }
  }
  // The case is one the deviation is for: with PEAC's test the face is lost at least once.
  EXPECT_LT(peac_worst, 0.5);
}

}  // namespace
}  // namespace tessera::segment
