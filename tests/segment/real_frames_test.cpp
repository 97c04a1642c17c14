// Real frames from the shared data (skipped when it is absent): sane plane counts and planar
// shares, and the structural invariants of the output.
#include <gtest/gtest.h>

#include "datasets/tum_sequence.h"
#include "slam/segment/frame_segmentation.h"
#include "tests/testing/test_data.h"

namespace tessera::segment {
namespace {

FrameSegmentation segmentRealFrame(const std::string& folder, std::size_t index) {
  const datasets::TumSequence seq(folder);
  const datasets::TumFrame f = seq.loadFrame(index);
  return segmentFrame(f.rgb, f.depth, seq.intrinsics().K);
}

void expectInvariants(const FrameSegmentation& s) {
  int planar = 0, valid = 0;
  for (int v = 0; v < s.segment_labels.rows; ++v) {
    for (int u = 0; u < s.segment_labels.cols; ++u) {
      const int l = s.segment_labels.at<int>(v, u);
      ASSERT_LT(l, s.numSegments());
      valid += l >= 0;
      planar += s.isPlane(l);
    }
  }
  EXPECT_EQ(valid, s.valid_pixels);
  EXPECT_EQ(planar, s.planar_pixels);
  for (const Plane& p : s.planes) {
    EXPECT_LT(p.normal.dot(p.centroid), 0.0);
    EXPECT_GT(p.d, 0.0);
    EXPECT_LT(std::sqrt(p.mse), 0.03) << "planes are flat to a few cm RMS";
  }
  for (const RegionEdge& e : s.plane_graph.edges) {
    EXPECT_LT(e.a, e.b);
    EXPECT_LT(e.b, static_cast<int>(s.planes.size()));
  }
}

TEST(RealFrames, CabinetKeyframe) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr3-cabinet-keyframes");
  for (std::size_t index : {0u, 10u, 30u}) {
    const FrameSegmentation s = segmentRealFrame(dir, index);
    SCOPED_TRACE("keyframe " + std::to_string(index) + ": " + s.summary());
    EXPECT_GE(s.planes.size(), 3u) << "floor and at least two cabinet faces";
    EXPECT_GE(s.planarShare(), 0.80);
    expectInvariants(s);
  }
}

TEST(RealFrames, TumFr1DeskFirstFrame) {
  TESSERA_REQUIRE_DATA(dir, "tum-fr1-desk-9");
  const FrameSegmentation s = segmentRealFrame(dir, 0);
  SCOPED_TRACE(s.summary());
  EXPECT_GE(s.planes.size(), 5u) << "desk, floor, monitor, keyboard, book ...";
  EXPECT_GE(s.planarShare(), 0.65);
  EXPECT_GE(s.superpixels.size(), 50u) << "clutter on the desk";
  EXPECT_GE(s.plane_graph.edges.size(), 1u);
  expectInvariants(s);
}

TEST(RealFrames, SevenScenesKitchenFirstFrame) {
  TESSERA_REQUIRE_DATA(dir, "7scenes-kitchen-1000");
  const FrameSegmentation s = segmentRealFrame(dir, 0);
  SCOPED_TRACE(s.summary());
  EXPECT_GE(s.planes.size(), 5u) << "floor, table top, cupboard fronts ...";
  EXPECT_GE(s.planarShare(), 0.55);
  expectInvariants(s);
}

}  // namespace
}  // namespace tessera::segment
