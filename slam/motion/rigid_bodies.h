#pragma once
// Planes with b_ij > b^ (0.9) form one planar rigid body (connected components of the merged
// E_p edges, METHOD.md stage 4, optionally with a test of every union of two groups), with one
// rule for planes whose motion is not measured: they
// carry no evidence that two bodies move alike, so they never bridge two bodies. Each joins the
// body of the measured neighbour it merges with best (lowest f, then longest border, then lowest
// index), if that body fits it clearly better than any other candidate body; weak planes left
// over form bodies among themselves.
#include <functional>
#include <vector>

namespace tessera::motion {

/// Scores of one E_p edge.
struct PlaneEdgeScore {
  int a = 0;         ///< plane index, a < b
  int b = 0;         ///< plane index
  int border = 0;    ///< border length from segment::RegionEdge, px
  double f = 0;      ///< motion discrepancy f(T_a, T_b), chi-square units
  double score = 0;  ///< merge score b_ab in [0, 1]
};

struct PlaneGrouping {
  /// Plane indices of every body, ascending; bodies ordered by their smallest plane index (the
  /// segmentation orders planes largest first, so body 0 holds the largest plane).
  std::vector<std::vector<int>> bodies;
  /// Body index of every plane.
  std::vector<int> body_of_plane;
};

/// Whether two groups of measured planes (ascending index lists) may become one body.
using MergeCheck = std::function<bool(const std::vector<int>&, const std::vector<int>&)>;

/// `measured[i]`: plane i's motion is measured (PlaneObservation::measured()). Edges with
/// score > threshold merge. With `check`, the merged edges between measured planes are taken in
/// ascending f (then index) and each one that would unite two different groups does so only if
/// check(group_a, group_b) agrees: plain connected components let a single edge that passed by
/// chance chain two bodies together, a test of the two whole groups does not. Deterministic for
/// any edge order. A weak plane joins its best candidate body only if every other candidate
/// body's f is at least `weak_margin` higher (0: ties go to the longer border).
PlaneGrouping groupPlanes(int num_planes, const std::vector<PlaneEdgeScore>& edges,
                          const std::vector<bool>& measured, double threshold,
                          double weak_margin = 0.0, const MergeCheck& check = {});

}  // namespace tessera::motion
