// Occluded pieces of one plane (SegmentOptions::join_occluded_planes, occluded_planes.h): a wall
// cut in two by a post in front of it is one plane; two coplanar walls with the background
// visible between them, and two pieces that touch across a seam (whatever stands in front of
// part of it), stay two; a piece that could continue either of two touching pieces joins
// neither.
#include <gtest/gtest.h>

#include <algorithm>
#include <map>

#include "slam/core/error.h"
#include "slam/segment/plane_extractor.h"
#include "tests/segment/synthetic_scene.h"

namespace tessera::segment {
namespace {

using testing::Rect;
using testing::Rendering;
using testing::Scene;

// A fronto-parallel rectangle at depth z, x in [x0, x1], y in [y0, y1] (camera frame = world).
Rect frontal(double x0, double x1, double y0, double y1, double z) {
  return {core::Vec3(x0, y0, z), core::Vec3(x1 - x0, 0, 0), core::Vec3(0, y1 - y0, 0)};
}

Rendering noisy(const Scene& s, const core::Intrinsics& K) {
  Rendering r = testing::render(s, K);
  testing::KinectNoise noise;
  noise.holes = 0;
  testing::degrade(r, noise);
  return r;
}

// Per plane of the extraction, how many valid pixels of GT face `face` it holds.
std::map<int, int> planesOfFace(const Rendering& r, const PlaneExtraction& pe, int face) {
  std::map<int, int> n;
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = 0; u < r.depth.cols; ++u) {
      if (r.face_ids.at<int>(v, u) != face || !(r.depth.at<float>(v, u) > 0.0f)) continue;
      if (const int l = pe.labels.at<int>(v, u); l >= 0) ++n[l];
    }
  }
  return n;
}

int facePixels(const Rendering& r, int face) {
  int n = 0;
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = 0; u < r.depth.cols; ++u) {
      n += r.face_ids.at<int>(v, u) == face && r.depth.at<float>(v, u) > 0.0f;
    }
  }
  return n;
}

double largestShare(const Rendering& r, const PlaneExtraction& pe, int face) {
  int best = 0;
  for (const auto& [plane, n] : planesOfFace(r, pe, face)) best = std::max(best, n);
  return static_cast<double>(best) / facePixels(r, face);
}

SegmentOptions withoutJoin() {
  SegmentOptions o;
  o.join_occluded_planes = false;
  return o;
}

TEST(OccludedPlanes, AWallBehindAPostIsOnePlane) {
  const core::Intrinsics K;
  Scene s;
  s.faces.push_back(frontal(-1.2, 1.2, -0.8, 0.8, 2.5));    // 0: the wall
  s.faces.push_back(frontal(-0.15, 0.15, -1.0, 1.0, 1.5));  // 1: a post cutting it in two
  for (const std::uint32_t seed : {1u, 2u}) {
    Rendering r = testing::render(s, K);
    testing::KinectNoise noise;
    noise.seed = seed;
    noise.holes = 0;
    testing::degrade(r, noise);
    const PlaneExtraction joined = extractPlanes(r.depth, K);
    const PlaneExtraction apart = extractPlanes(r.depth, K, withoutJoin());
    EXPECT_GT(largestShare(r, joined, 0), 0.95) << "seed " << seed;
    EXPECT_LT(largestShare(r, apart, 0), 0.6) << "seed " << seed << " (the two halves)";
    EXPECT_EQ(joined.planes.size() + 1, apart.planes.size());
    // The joint plane is re-fitted on both halves: the wall's own plane.
    const int l = planesOfFace(r, joined, 0).begin()->first;
    const Plane& p = joined.planes[static_cast<std::size_t>(l)];
    EXPECT_NEAR(p.normal.z(), -1.0, 1e-3);
    EXPECT_NEAR(p.d, 2.5, 0.01);
  }
}

TEST(OccludedPlanes, CoplanarWallsWithTheBackgroundBetweenThemStayTwo) {
  const core::Intrinsics K;
  Scene s;
  s.faces.push_back(frontal(-1.2, -0.15, -0.8, 0.8, 2.5));  // 0: left wall
  s.faces.push_back(frontal(0.15, 1.2, -0.8, 0.8, 2.5));    // 1: right wall, same plane
  s.faces.push_back(frontal(-3.0, 3.0, -2.0, 2.0, 4.0));    // 2: the background
  s.faces.push_back(frontal(-0.1, 0.1, -0.2, 0.2, 1.5));    // 3: something in front of the gap
  const Rendering r = noisy(s, K);
  const PlaneExtraction pe = extractPlanes(r.depth, K);
  const std::map<int, int> left = planesOfFace(r, pe, 0), right = planesOfFace(r, pe, 1);
  ASSERT_FALSE(left.empty());
  ASSERT_FALSE(right.empty());
  auto main = [](const std::map<int, int>& m) {
    return std::max_element(m.begin(), m.end(),
                            [](auto& a, auto& b) { return a.second < b.second; })
        ->first;
  };
  EXPECT_NE(main(left), main(right));
  EXPECT_GT(largestShare(r, pe, 0), 0.9);
  EXPECT_GT(largestShare(r, pe, 1), 0.9);
}

TEST(OccludedPlanes, PiecesTouchingAcrossASeamStayTwoWhateverIsInFront) {
  const core::Intrinsics K;
  Scene s;
  s.faces.push_back(frontal(-1.2, 1.2, -0.8, 0.8, 2.5));    // 0: one plane ...
  s.faces.push_back(frontal(-0.1, 0.1, -0.15, 0.15, 1.5));  // 1: a "hand" over part of the seam
  Rendering r = noisy(s, K);
  // ... with a 3 px seam without depth down the middle (the edge between two stacked boxes):
  // the blocks across it are rejected, so the agglomeration sees two pieces that touch.
  const int u0 = static_cast<int>(K.cx) - 1;
  for (int v = 0; v < r.depth.rows; ++v) {
    for (int u = u0; u < u0 + 3; ++u) {
      if (r.face_ids.at<int>(v, u) == 0) {
        r.depth.at<float>(v, u) = 0.0f;
        r.face_ids.at<int>(v, u) = -1;
      }
    }
  }
  // Pixels of face 0 left and right of the seam.
  const PlaneExtraction pe = extractPlanes(r.depth, K);
  const PlaneExtraction apart = extractPlanes(r.depth, K, withoutJoin());
  // The seam splits the face without the join ...
  ASSERT_LT(largestShare(r, apart, 0), 0.6);
  // ... and the join leaves the two touching pieces apart.
  EXPECT_EQ(pe.planes.size(), apart.planes.size());
  EXPECT_LT(largestShare(r, pe, 0), 0.6);
}

TEST(OccludedPlanes, APieceThatCouldContinueEitherOfTwoTouchingPiecesStaysAlone) {
  const core::Intrinsics K;
  Scene s;
  s.faces.push_back(frontal(-1.2, 1.2, -0.8, 0.8, 2.5));     // 0: a wall ...
  s.faces.push_back(frontal(-0.35, -0.05, -1.0, 1.0, 1.5));  // 1: ... behind a post
  Rendering r = noisy(s, K);
  // Right of the post a 3 px seam without depth across the wall (two stacked boxes' faces): the
  // left piece could continue the upper or the lower one, and noise would pick.
  const int v0 = static_cast<int>(K.cy) - 1;
  for (int v = v0; v < v0 + 3; ++v) {
    for (int u = static_cast<int>(K.cx) - 25; u < r.depth.cols; ++u) {  // from inside the post
      if (r.face_ids.at<int>(v, u) == 0) {
        r.depth.at<float>(v, u) = 0.0f;
        r.face_ids.at<int>(v, u) = -1;
      }
    }
  }
  const PlaneExtraction apart = extractPlanes(r.depth, K, withoutJoin());
  const PlaneExtraction pe = extractPlanes(r.depth, K);
  SegmentOptions guess;
  guess.join_refuse_ambiguous = false;
  const PlaneExtraction guessed = extractPlanes(r.depth, K, guess);
  const std::size_t pieces = planesOfFace(r, apart, 0).size();
  ASSERT_EQ(pieces, 3u) << "left, upper right, lower right";
  EXPECT_EQ(planesOfFace(r, pe, 0).size(), pieces);
  EXPECT_EQ(pe.planes.size(), apart.planes.size());
  // Without the rule the left piece joins one of them (the larger, first in index order).
  EXPECT_EQ(planesOfFace(r, guessed, 0).size(), pieces - 1);
}

TEST(OccludedPlanes, SameBitsForAnyThreadCountAndOptionValidation) {
  const core::Intrinsics K;
  Scene s;
  s.faces.push_back(frontal(-1.2, 1.2, -0.8, 0.8, 2.5));
  s.faces.push_back(frontal(-0.15, 0.15, -1.0, 1.0, 1.5));
  const Rendering r = noisy(s, K);
  SegmentOptions serial;
  serial.parallel = false;
  const PlaneExtraction a = extractPlanes(r.depth, K);
  const PlaneExtraction b = extractPlanes(r.depth, K, serial);
  ASSERT_EQ(a.planes.size(), b.planes.size());
  EXPECT_EQ(cv::norm(a.labels, b.labels, cv::NORM_INF), 0.0);
  SegmentOptions bad;
  bad.join_max_behind_share = 1.5;
  EXPECT_THROW(bad.validate(), core::ParameterError);
}

}  // namespace
}  // namespace tessera::segment
