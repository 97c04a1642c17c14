#pragma once
// PEAC's agglomerative hierarchical clustering of the block graph: repeatedly merge the pair of
// adjacent regions whose union has the smallest plane-fit MSE, as long as that MSE is below the
// depth-dependent threshold and the two normals agree. Regions with enough pixels are planes.
#include <vector>

#include "slam/segment/block_grid.h"
#include "slam/segment/plane_moments.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

struct BlockClustering {
  /// Per block (row-major, as BlockGrid): index into `regions`, or -1 (rejected block, or a
  /// region below the minimum support).
  std::vector<int> block_region;
  /// Moments of the regions with at least `min_pixels` points, largest first (ties: smallest
  /// block index first), so the numbering is deterministic.
  std::vector<PlaneMoments> regions;
  int initial_nodes = 0;  ///< accepted blocks
  int initial_edges = 0;  ///< block-graph edges that passed the init angle test
  int merges = 0;         ///< merges performed
};

BlockClustering clusterBlocks(const BlockGrid& grid, int min_pixels, const SegmentOptions& o);

}  // namespace tessera::segment
