// Plane extraction on ray-cast analytic scenes with Kinect-like noise: every face of at least
// the minimum support is found, with an accurate normal, and no plane crosses a crease.
#include <gtest/gtest.h>

#include "slam/segment/plane_extractor.h"
#include "tests/segment/plane_metrics.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

using testing::Rendering;
using testing::Scene;

core::Intrinsics vga() { return core::Intrinsics{}; }  // 525 525 319.5 239.5, 640x480

struct Case {
  Scene (*make)();
  std::uint32_t seed;
  // gtest would otherwise print the struct's bytes, padding included.
  friend void PrintTo(const Case& c, std::ostream* os) {
    *os << c.make().name << ", seed " << c.seed;
  }
};

class SyntheticPlanes : public ::testing::TestWithParam<Case> {};

TEST_P(SyntheticPlanes, FindsEveryFaceAccurately) {
  const Scene scene = GetParam().make();
  Rendering r = testing::render(scene, vga());
  testing::KinectNoise noise;
  noise.seed = GetParam().seed;
  testing::degrade(r, noise);
  const PlaneExtraction pe = extractPlanes(r.depth, vga());
  const testing::PlaneScores s = testing::scorePlanes(r, scene.creases, pe.labels, pe.planes, 3000);
  SCOPED_TRACE(scene.name + ": " + s.describe());
  ASSERT_FALSE(s.faces.empty());
  EXPECT_GE(s.recall, 0.95);
  EXPECT_GE(s.precision, 0.95);
  EXPECT_LT(s.max_normal_error_deg, 1.5);
  // No plane straddles two faces that meet at an edge: what a plane holds of the second face
  // is the noise band along their edge (pixels within noise of both planes), not a piece of it.
  // A real straddle (two faces merged) puts 10-50 % of a plane on its second face; the band is
  // 1-3 % of the box's faces (a few px along a 200 px edge, wider on faces seen obliquely).
  EXPECT_LT(s.worst_crease_share, 0.05) << "a plane covers two faces that meet at an edge";
  EXPECT_LT(s.worst_straddle, 0.03) << "a plane reaches more than 4 px into another face";
  for (const Plane& p : pe.planes) {
    EXPECT_LT(p.normal.dot(p.centroid), 0.0) << "normal must point toward the camera";
    EXPECT_GT(p.d, 0.0);
    EXPECT_NEAR(p.normal.norm(), 1.0, 1e-9);
    EXPECT_NEAR(p.signedDistance(p.centroid), 0.0, 1e-9);
  }
  // Labels and plane records agree.
  std::vector<int> count(pe.planes.size(), 0);
  for (int v = 0; v < pe.labels.rows; ++v) {
    for (int u = 0; u < pe.labels.cols; ++u) {
      const int l = pe.labels.at<int>(v, u);
      ASSERT_GE(l, -1);
      ASSERT_LT(l, static_cast<int>(pe.planes.size()));
      if (l >= 0) {
        ASSERT_GT(r.depth.at<float>(v, u), 0.0f) << "a pixel without depth is on a plane";
        ++count[l];
      }
    }
  }
  for (std::size_t i = 0; i < pe.planes.size(); ++i) {
    EXPECT_EQ(count[i], pe.planes[i].pixels);
    EXPECT_GE(pe.planes[i].pixels, 3000);
    if (i > 0) {
      EXPECT_LE(pe.planes[i].pixels, pe.planes[i - 1].pixels) << "largest first";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(
    Scenes, SyntheticPlanes,
    ::testing::Values(Case{testing::roomCorner, 1}, Case{testing::roomCorner, 7},
                      Case{testing::boxOnFloor, 2}, Case{testing::boxOnFloor, 8},
                      Case{testing::twoParallelPlanes, 3}, Case{testing::tiltedPlane, 4}));

TEST(SyntheticPlanes, NoiseFreeFitsAreExact) {
  const Scene scene = testing::boxOnFloor();
  const Rendering r = testing::render(scene, vga());
  const PlaneExtraction pe = extractPlanes(r.depth, vga());
  const testing::PlaneScores s = testing::scorePlanes(r, scene.creases, pe.labels, pe.planes, 3000);
  SCOPED_TRACE(s.describe());
  EXPECT_EQ(s.recall, 1.0);
  EXPECT_EQ(s.precision, 1.0);
  EXPECT_LT(s.max_normal_error_deg, 0.05);
  EXPECT_LT(s.worst_crease_share, 0.05);
  for (const testing::FaceScore& f : s.faces) {
    EXPECT_NEAR(pe.planes[f.plane].d, r.offsets[f.face], 1e-3);
    EXPECT_GT(f.iou, 0.93);
  }
}

TEST(SyntheticPlanes, ScalesWithResolution) {
  // At QVGA the block size and minimum support scale down; the same faces are found.
  const core::Intrinsics qvga = vga().scaled(0.5);
  const Scene scene = testing::roomCorner();
  Rendering r = testing::render(scene, qvga);
  testing::degrade(r, {});
  const PlaneExtraction pe = extractPlanes(r.depth, qvga);
  const testing::PlaneScores s = testing::scorePlanes(r, scene.creases, pe.labels, pe.planes, 750);
  SCOPED_TRACE(s.describe());
  EXPECT_GE(s.recall, 0.95);
  EXPECT_GE(s.precision, 0.95);
  EXPECT_LT(s.max_normal_error_deg, 1.5);
}

}  // namespace
}  // namespace tessera::segment
