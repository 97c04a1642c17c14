#pragma once
// Super-pixels over the valid pixels that are on no plane (people, clutter, curved objects):
// the non-planar segments V^np of the frame representation. Our own SLIC (Achanta et al., TPAMI
// 2012) restricted to that mask and run at reduced resolution (children averaged over the mask
// only), on position, Y'CbCr colour and relative depth.
//
// Why not OpenCV ximgproc: its SLIC (107 ms at VGA), SEEDS (67 ms) and ScanSegment (8-13 ms)
// cannot be restricted to a mask and cost more than the whole ~2 ms budget of this step; running
// SLIC on the masked pixels only, at half resolution, does 4-10x less work.
#include <Eigen/Core>
#include <memory>
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/se3.h"
#include "slam/segment/organized_cloud.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

struct Superpixel {
  int pixels = 0;                                            ///< at full resolution
  double mean_depth = 0;                                     ///< m
  core::Vec3 centroid = core::Vec3::Zero();                  ///< mean 3D point, m
  Eigen::Vector2d image_centroid = Eigen::Vector2d::Zero();  ///< mean (u, v), px
  cv::Vec3d mean_bgr = cv::Vec3d(0, 0, 0);  ///< mean colour, 0..255 (0 without colour)
};

struct SuperpixelSegmentation {
  std::vector<Superpixel> superpixels;
  /// CV_32SC1, full resolution: index into `superpixels`, -1 for pixels outside the mask (on a
  /// plane or without valid depth). Indices are numbered in raster order of first appearance.
  cv::Mat labels;
};

/// Super-pixels of the pixels with valid depth in `cloud` and a negative `plane_labels` value.
/// `bgr` is CV_8UC3 of the same size, or empty for depth-only super-pixels. Throws
/// core::ParameterError for mismatched sizes or types.
/// Buffers of computeSuperpixels (opaque), kept by a caller that runs it every frame.
struct SuperpixelScratch {
  SuperpixelScratch();
  ~SuperpixelScratch();
  SuperpixelScratch(SuperpixelScratch&&) noexcept;
  SuperpixelScratch& operator=(SuperpixelScratch&&) noexcept;
  struct Buffers;
  std::unique_ptr<Buffers> buffers;
};

SuperpixelSegmentation computeSuperpixels(const cv::Mat& bgr, const OrganizedCloud& cloud,
                                          const cv::Mat& plane_labels,
                                          const SegmentOptions& options);
/// The same into `out`, reusing its label image and the scratch buffers.
void computeSuperpixels(const cv::Mat& bgr, const OrganizedCloud& cloud,
                        const cv::Mat& plane_labels, const SegmentOptions& options,
                        SuperpixelSegmentation& out, SuperpixelScratch& scratch);

}  // namespace tessera::segment
