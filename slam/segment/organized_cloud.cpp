#include "slam/segment/organized_cloud.h"

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "slam/core/error.h"
#include "slam/segment/row_chunks.h"

namespace tessera::segment {

OrganizedCloud backProjectDepth(const cv::Mat& depth, const core::Intrinsics& K, bool parallel) {
  OrganizedCloud cloud;
  backProjectDepth(depth, K, parallel, cloud);
  return cloud;
}

void backProjectDepth(const cv::Mat& depth, const core::Intrinsics& K, bool parallel,
                      OrganizedCloud& cloud) {
  if (!K.isValid()) throw core::ParameterError("segment: invalid intrinsics");
  if (depth.empty()) throw core::ParameterError("segment: empty depth image");
  if (depth.type() != CV_32FC1) {
    throw core::ParameterError("segment: depth must be CV_32FC1 in metres (got OpenCV type " +
                               std::to_string(depth.type()) + ")");
  }
  if (depth.cols != K.width || depth.rows != K.height) {
    throw core::ParameterError("segment: depth image is " + std::to_string(depth.cols) + "x" +
                               std::to_string(depth.rows) + " but the intrinsics are for " +
                               std::to_string(K.width) + "x" + std::to_string(K.height));
  }
  cloud.xyz.create(depth.rows, depth.cols, CV_32FC3);
  cloud.z.create(depth.rows, depth.cols, CV_32FC1);
  // Per-column and per-row ray slopes: back-projection becomes two multiplies per pixel.
  std::vector<float>& kx = cloud.ray_x;
  std::vector<float>& ky = cloud.ray_y;
  kx.resize(depth.cols);
  ky.resize(depth.rows);
  for (int u = 0; u < depth.cols; ++u) kx[u] = static_cast<float>((u - K.cx) / K.fx);
  for (int v = 0; v < depth.rows; ++v) ky[v] = static_cast<float>((v - K.cy) / K.fy);

  constexpr float kInf = std::numeric_limits<float>::infinity();
  const int chunks = rowChunkCount(depth.rows);
  std::vector<int> valid_per_chunk(chunks, 0);
  forEachRowChunk(depth.rows, parallel, [&](int chunk, int v0, int v1) {
    int valid = 0;
    for (int v = v0; v < v1; ++v) {
      const float* d = depth.ptr<float>(v);
      cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
      float* zo = cloud.z.ptr<float>(v);
      const float kyv = ky[v];
      // Branch-free so that it vectorises; NaN fails every comparison, so it is rejected too.
      for (int u = 0; u < depth.cols; ++u) {
        const float z = d[u];
        const bool ok = z > 0.0f && z < kInf;
        const float zz = ok ? z : 0.0f;
        p[u] = cv::Vec3f(kx[u] * zz, kyv * zz, zz);
        zo[u] = zz;
        valid += ok;
      }
    }
    valid_per_chunk[chunk] = valid;
  });
  cloud.valid_pixels = 0;
  for (int c : valid_per_chunk) cloud.valid_pixels += c;
}

}  // namespace tessera::segment
