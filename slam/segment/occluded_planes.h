#pragma once
// One surface seen in several pieces: a box face behind a person, a wall on both sides of a box,
// a floor cut by an object. PEAC merges only regions that touch in the block graph, so each
// piece becomes its own plane; each is then a fraction of the surface (a poorer fit, fewer
// keypoints for its motion, and no match in plane association once the occluder moves). This
// step joins two refined regions when they pass the extractor's own merge test (the union's
// plane-fit MSE below T_mse at its depth, the residual the union adds explained by noise, the
// normals' angle test) AND the image between them shows something IN FRONT of the joint plane
// (an occluder) or the plane itself, never something behind it (two coplanar stacks with
// background visible between them stay two planes) AND the pieces do not touch (touching pieces
// are ones the agglomeration refused across a seam, such as two stacked boxes' faces).
#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_refinement.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// Joins occluded pieces of one plane in `refined` (labels and moments; regions keep their
/// indices, a joined region's moments move to the smaller index, its own become empty and its
/// pixels are relabelled; finalizePlanes then drops the empty ones). Every region takes part,
/// also one below the plane minimum (a piece too small to be a plane on its own is rescued by
/// its sibling). Pairs are tested in index order (regions are numbered by size), a union with
/// its grown moments: deterministic. Returns the number of joins; SegmentOptions::
/// join_occluded_planes = false does nothing.
int joinOccludedPlanes(const OrganizedCloud& cloud, const SegmentOptions& o,
                       RefinedLabels& refined);

}  // namespace tessera::segment
