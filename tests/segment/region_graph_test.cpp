// Region graphs: E_p links planes that touch in the image and in 3D, E_np links touching
// super-pixels; both are symmetric and agree with the label image.
#include <gtest/gtest.h>

#include <map>
#include <set>

#include "slam/segment/frame_segmentation.h"
#include "slam/segment/organized_cloud.h"
#include "tests/segment/plane_metrics.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

core::Intrinsics vga() { return core::Intrinsics{}; }

// Plane index of each ground-truth face (-1 if not found).
std::vector<int> planeOfFace(const testing::Scene& scene, const testing::Rendering& r,
                             const FrameSegmentation& s) {
  cv::Mat planes = s.segment_labels.clone();
  planes.setTo(-1, planes >= static_cast<int>(s.planes.size()));
  const testing::PlaneScores sc = testing::scorePlanes(r, scene.creases, planes, s.planes, 3000);
  std::vector<int> out(scene.faces.size(), -1);
  for (const testing::FaceScore& f : sc.faces) {
    if (f.iou >= 0.5) out[f.face] = f.plane;
  }
  return out;
}

void expectWellFormed(const RegionGraph& g) {
  for (std::size_t i = 0; i < g.edges.size(); ++i) {
    const RegionEdge& e = g.edges[i];
    EXPECT_LT(e.a, e.b);
    EXPECT_GE(e.a, 0);
    EXPECT_LT(e.b, g.nodes);
    EXPECT_GT(e.border, 0);
    if (i > 0) {
      const RegionEdge& p = g.edges[i - 1];
      EXPECT_TRUE(p.a < e.a || (p.a == e.a && p.b < e.b)) << "edges sorted and unique";
    }
    EXPECT_EQ(g.find(e.a, e.b), &e);
    EXPECT_EQ(g.find(e.b, e.a), &e);
  }
  const auto adj = g.adjacency();
  ASSERT_EQ(static_cast<int>(adj.size()), g.nodes);
  std::size_t entries = 0;
  for (int a = 0; a < g.nodes; ++a) {
    for (int b : adj[a]) {
      EXPECT_NE(std::find(adj[b].begin(), adj[b].end(), a), adj[b].end()) << "symmetric";
      ++entries;
    }
  }
  EXPECT_EQ(entries, 2 * g.edges.size());
}

TEST(RegionGraph, BoxSceneLinksTouchingFacesOnly) {
  const testing::Scene scene = testing::boxOnFloor();
  testing::Rendering r = testing::render(scene, vga());
  testing::degrade(r, {});
  const FrameSegmentation s = segmentFrame(cv::Mat(), r.depth, vga());
  expectWellFormed(s.plane_graph);
  const std::vector<int> p = planeOfFace(scene, r, s);
  const int floor = p[0], wall = p[1], front = p[2], left = p[4], top = p[6];
  ASSERT_GE(floor, 0);
  ASSERT_GE(wall, 0);
  ASSERT_GE(front, 0);
  ASSERT_GE(left, 0);
  ASSERT_GE(top, 0);
  // Faces that meet at an edge.
  const std::vector<std::pair<int, int>> touching = {
      {floor, front}, {floor, left}, {front, left}, {front, top}, {left, top}};
  for (const auto& [a, b] : touching) {
    const RegionEdge* e = s.plane_graph.find(a, b);
    ASSERT_NE(e, nullptr) << "planes " << a << " and " << b << " meet at an edge";
    EXPECT_LT(e->median_gap, 0.05);
    EXPECT_GT(e->border, 50);
  }
  // The box top is next to the wall in the image but a metre in front of it.
  EXPECT_EQ(s.plane_graph.find(top, wall), nullptr);
}

TEST(RegionGraph, OccludingParallelPlaneIsNotLinked) {
  const testing::Scene scene = testing::twoParallelPlanes();
  testing::Rendering r = testing::render(scene, vga());
  testing::degrade(r, {});
  const FrameSegmentation s = segmentFrame(cv::Mat(), r.depth, vga());
  ASSERT_EQ(s.planes.size(), 2u);
  EXPECT_TRUE(s.plane_graph.edges.empty()) << "0.6 m apart in depth along their border";
  // With an unbounded 3D tolerance they are image neighbours.
  SegmentOptions o;
  o.plane_graph_gap_abs = 10.0;
  const FrameSegmentation loose = segmentFrame(cv::Mat(), r.depth, vga(), o);
  ASSERT_EQ(loose.plane_graph.edges.size(), 1u);
  EXPECT_NEAR(loose.plane_graph.edges[0].median_gap, 0.6, 0.15);
}

TEST(RegionGraph, SuperpixelGraphIsExactlyTheTouchingPairs) {
  const testing::Scene scene = testing::boxOnFloor();
  testing::Rendering r = testing::render(scene, vga());
  testing::KinectNoise noise;
  noise.holes = 60;
  testing::degrade(r, noise);
  // Bumps on the floor make part of it non-planar.
  for (int v = 380; v < 480; ++v) {
    for (int u = 0; u < 300; ++u) r.depth.at<float>(v, u) += 0.03f * std::sin(u * 0.2f);
  }
  const FrameSegmentation s = segmentFrame(cv::Mat(), r.depth, vga());
  const RegionGraph& g = s.superpixel_graph;
  ASSERT_GT(g.edges.size(), 20u);
  expectWellFormed(g);
  const int P = static_cast<int>(s.planes.size());
  std::map<std::pair<int, int>, int> pairs;
  const cv::Mat& l = s.segment_labels;
  for (int v = 0; v < l.rows; ++v) {
    for (int u = 0; u < l.cols; ++u) {
      const int a = l.at<int>(v, u);
      if (a < P) continue;
      constexpr int kSteps[2][2] = {{1, 0}, {0, 1}};
      for (const auto& [du, dv] : kSteps) {
        if (u + du >= l.cols || v + dv >= l.rows) continue;
        const int b = l.at<int>(v + dv, u + du);
        if (b < P || b == a) continue;
        ++pairs[{std::min(a, b) - P, std::max(a, b) - P}];
      }
    }
  }
  ASSERT_EQ(pairs.size(), g.edges.size());
  for (const RegionEdge& e : g.edges) {
    const auto it = pairs.find({e.a, e.b});
    ASSERT_NE(it, pairs.end());
    EXPECT_EQ(it->second, e.border);
    EXPECT_GE(e.median_gap, 0.0);
  }
}

TEST(RegionGraph, PlaneEdgesHaveBorderPixels) {
  const testing::Scene scene = testing::roomCorner();
  testing::Rendering r = testing::render(scene, vga());
  testing::degrade(r, {});
  const FrameSegmentation s = segmentFrame(cv::Mat(), r.depth, vga());
  expectWellFormed(s.plane_graph);
  EXPECT_EQ(s.plane_graph.edges.size(), 3u) << "floor and two walls all meet";
  // Every edge is backed by label pixels of both planes within the gap along a row or column.
  const cv::Mat& l = s.segment_labels;
  const int gap = SegmentOptions{}.planeGraphGapFor(l.cols) + 1;
  for (const RegionEdge& e : s.plane_graph.edges) {
    int found = 0;
    for (int v = 0; v < l.rows; ++v) {
      for (int u = 0; u < l.cols; ++u) {
        if (l.at<int>(v, u) != e.a) continue;
        for (int k = 1; k <= gap; ++k) {
          found += (u + k < l.cols && l.at<int>(v, u + k) == e.b) ||
                   (v + k < l.rows && l.at<int>(v + k, u) == e.b) ||
                   (u >= k && l.at<int>(v, u - k) == e.b) || (v >= k && l.at<int>(v - k, u) == e.b);
        }
      }
    }
    EXPECT_GE(found, e.border / 2) << e.a << "-" << e.b;
  }
}

}  // namespace
}  // namespace tessera::segment
