#pragma once
// The organized point cloud of a depth image: one camera-frame 3D point per pixel, in the pixel
// grid, which is what makes PEAC-style block fitting and image-space adjacency cheap.
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/intrinsics.h"

namespace tessera::segment {

struct OrganizedCloud {
  /// CV_32FC3, (x, y, z) in metres in the camera frame (x right, y down, z forward); z = 0 (and
  /// x = y = 0) marks a pixel without valid depth.
  cv::Mat xyz;
  /// CV_32FC1: the z channel alone (0 = invalid), contiguous for the depth-only tests.
  cv::Mat z;
  /// Ray slopes: x = ray_x[u] z, y = ray_y[v] z ((u - cx) / fx and (v - cy) / fy).
  std::vector<float> ray_x, ray_y;
  int valid_pixels = 0;  ///< pixels with z > 0

  int width() const { return xyz.cols; }
  int height() const { return xyz.rows; }
  const cv::Vec3f& at(int u, int v) const { return xyz.ptr<cv::Vec3f>(v)[u]; }
  bool valid(int u, int v) const { return xyz.ptr<cv::Vec3f>(v)[u][2] > 0.0f; }
};

/// Back-projects `depth` (CV_32FC1, metres). Zero, negative, NaN and infinite depths are treated
/// as invalid: real sensors and converters produce all of them for "no reading". Throws
/// core::ParameterError if depth is empty, not CV_32FC1, or its size differs from the
/// intrinsics' width x height, or the intrinsics are invalid.
OrganizedCloud backProjectDepth(const cv::Mat& depth, const core::Intrinsics& K,
                                bool parallel = true);
/// The same into `out`, reusing its buffers when the size is unchanged (a per-frame pipeline
/// then allocates nothing: fresh multi-megabyte buffers cost more in page faults than the
/// back-projection itself).
void backProjectDepth(const cv::Mat& depth, const core::Intrinsics& K, bool parallel,
                      OrganizedCloud& out);

}  // namespace tessera::segment
