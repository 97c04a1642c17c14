#pragma once
// PEAC's initialisation: the image is cut into square blocks, each fitted with a plane and kept
// only if it has no missing depth, no depth discontinuity and a small fit error. Kept blocks are
// the nodes of the graph that agglomerative merging works on.
#include <cstdint>
#include <vector>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane_moments.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

enum class BlockStatus : std::uint8_t {
  kPlanar = 0,         ///< fitted and accepted
  kMissingDepth = 1,   ///< more invalid pixels than block_max_invalid_fraction
  kDiscontinuous = 2,  ///< a 4-neighbour depth step above T_dz
  kHighMse = 3,        ///< plane-fit MSE above T_mse(z) with the init eps
};

struct BlockGrid {
  int block_size = 0;  ///< side in pixels
  int cols = 0;        ///< blocks per row: width / block_size (the remainder joins the last)
  int rows = 0;        ///< blocks per column
  std::vector<BlockStatus> status;    ///< per block, row-major
  std::vector<PlaneMoments> moments;  ///< of the block's valid points (set for kPlanar only)
  std::vector<core::Vec3> normal;     ///< unit, toward the camera (kPlanar only)

  int index(int bx, int by) const { return by * cols + bx; }
  /// Block of a pixel; pixels of the right and bottom remainder strips map to the last block.
  int blockOfPixel(int u, int v) const;
  /// Pixel rectangle of a block, remainder strips included: [u0, u1) x [v0, v1).
  void pixelRange(int bx, int by, int& u0, int& u1, int& v0, int& v1, int width, int height) const;
};

/// Fits every block of the cloud. Throws nothing for degenerate content (an all-invalid cloud
/// gives only kMissingDepth blocks).
BlockGrid initBlocks(const OrganizedCloud& cloud, const SegmentOptions& options);
/// The same into `out`, reusing its buffers.
void initBlocks(const OrganizedCloud& cloud, const SegmentOptions& options, BlockGrid& out);

}  // namespace tessera::segment
