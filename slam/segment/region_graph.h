#pragma once
// Adjacency graphs of the frame's segments: E_p between planes (adjacent in the image AND close
// in 3D along the shared border, so that an occluding plane is not linked to the wall behind
// it) and E_np between super-pixels (adjacent in the image). The solver's smoothness term G_r
// runs over these edges.
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// An undirected edge, stored once with a < b.
struct RegionEdge {
  int a = 0;
  int b = 0;
  /// Border pixel pairs found between the two regions (one per pixel and direction, right and
  /// down): a border length in pixels, up to a factor ~1-2 depending on its orientation.
  int border = 0;
  /// Median 3D distance of the border pixel pairs, m.
  double median_gap = 0;
  /// Mean depth of the border pixel pairs, m.
  double mean_depth = 0;
};

struct RegionGraph {
  int nodes = 0;
  /// Sorted by (a, b), no duplicates, a < b.
  std::vector<RegionEdge> edges;

  /// Neighbours of every node, ascending (each edge appears in both lists).
  std::vector<std::vector<int>> adjacency() const;
  /// The edge between a and b in either order, or nullptr.
  const RegionEdge* find(int a, int b) const;
};

/// Buffers of the graph builders (opaque), kept by a caller that runs them every frame.
struct GraphScratch {
  GraphScratch();
  ~GraphScratch();
  GraphScratch(GraphScratch&&) noexcept;
  GraphScratch& operator=(GraphScratch&&) noexcept;
  struct Buffers;
  std::unique_ptr<Buffers> buffers;
};

/// E_p from plane labels (CV_32SC1, index or -1). Pairs are the first plane pixel to the right
/// and below each plane pixel, skipping at most planeGraphGapFor(width) non-plane pixels; an
/// edge is kept when it has at least plane_graph_min_border pairs and their median 3D gap is
/// below plane_graph_gap_abs + plane_graph_gap_rel * mean depth.
RegionGraph buildPlaneGraph(const cv::Mat& plane_labels, int num_planes,
                            const OrganizedCloud& cloud, const SegmentOptions& options,
                            GraphScratch* scratch = nullptr);

/// E_np from super-pixel labels (CV_32SC1, index or -1): 4-neighbour pixel pairs with two
/// different labels; every such pair gives an edge (no 3D test: super-pixels already follow
/// depth edges, and the solver needs a connected graph over the non-planar area).
RegionGraph buildSuperpixelGraph(const cv::Mat& superpixel_labels, int num_superpixels,
                                 const OrganizedCloud& cloud, GraphScratch* scratch = nullptr);

}  // namespace tessera::segment
