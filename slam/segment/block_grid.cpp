#include "slam/segment/block_grid.h"

#include <algorithm>
#include <cmath>

#include "slam/segment/plane_thresholds.h"
#include "slam/segment/row_chunks.h"

namespace tessera::segment {

int BlockGrid::blockOfPixel(int u, int v) const {
  return index(std::min(u / block_size, cols - 1), std::min(v / block_size, rows - 1));
}

void BlockGrid::pixelRange(int bx, int by, int& u0, int& u1, int& v0, int& v1, int width,
                           int height) const {
  u0 = bx * block_size;
  v0 = by * block_size;
  u1 = bx == cols - 1 ? width : u0 + block_size;
  v1 = by == rows - 1 ? height : v0 + block_size;
}

namespace {

// Invalid pixels of a block, from the contiguous z image; stops counting past `limit`.
int invalidCount(const cv::Mat& z, int u0, int u1, int v0, int v1, int limit) {
  int invalid = 0;
  for (int v = v0; v < v1 && invalid <= limit; ++v) {
    const float* zr = z.ptr<float>(v);
    for (int u = u0; u < u1; ++u) invalid += zr[u] <= 0.0f;
  }
  return invalid;
}

// A depth step between 4-neighbours above T_dz(z) = alpha z + beta; pairs with an invalid
// pixel are skipped. Branch-free per row so that it vectorises.
bool hasDiscontinuity(const cv::Mat& z, int u0, int u1, int v0, int v1, const SegmentOptions& o) {
  const float alpha = static_cast<float>(o.discontinuity_alpha);
  const float beta = static_cast<float>(o.discontinuity_beta);
  int jump = 0;
  for (int v = v0; v < v1; ++v) {
    const float* zr = z.ptr<float>(v);
    for (int u = u0; u + 1 < u1; ++u) {
      const float a = zr[u], b = zr[u + 1];
      jump |= (a > 0.0f) & (b > 0.0f) & (std::abs(b - a) > alpha * a + beta);
    }
    if (v + 1 < v1) {
      const float* zb = z.ptr<float>(v + 1);
      for (int u = u0; u < u1; ++u) {
        const float a = zr[u], b = zb[u];
        jump |= (a > 0.0f) & (b > 0.0f) & (std::abs(b - a) > alpha * a + beta);
      }
    }
  }
  return jump != 0;
}

// Moments of a block's valid points, accumulated in float relative to the block's centre pixel
// (or its first valid one): ~100 points of similar size lose no precision. They are shifted to
// the origin in double afterwards, so that blocks can be summed over the whole image. `dense`
// blocks (no invalid pixel, the usual case) skip the validity test.
template <bool kDense>
PlaneMoments blockMoments(const OrganizedCloud& cloud, int u0, int u1, int v0, int v1) {
  cv::Vec3f origin = cloud.at((u0 + u1) / 2, (v0 + v1) / 2);
  for (int v = v0; v < v1 && !(origin[2] > 0.0f); ++v) {
    const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
    for (int u = u0; u < u1; ++u) {
      if (p[u][2] > 0.0f) {
        origin = p[u];
        break;
      }
    }
  }
  const float ox = origin[0], oy = origin[1], oz = origin[2];
  float cnt = 0, ax = 0, ay = 0, az = 0, axx = 0, axy = 0, axz = 0, ayy = 0, ayz = 0, azz = 0;
  for (int v = v0; v < v1; ++v) {
    const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
    for (int u = u0; u < u1; ++u) {
      if (!kDense && !(p[u][2] > 0.0f)) continue;
      const float x = p[u][0] - ox, y = p[u][1] - oy, dz = p[u][2] - oz;
      cnt += 1;
      ax += x, ay += y, az += dz;
      axx += x * x, axy += x * y, axz += x * dz, ayy += y * y, ayz += y * dz, azz += dz * dz;
    }
  }
  PlaneMoments m;
  const double n = cnt, X = ox, Y = oy, Z = oz;
  m.n = n;
  m.sx = ax + n * X;
  m.sy = ay + n * Y;
  m.sz = az + n * Z;
  m.sxx = axx + 2.0 * X * ax + n * X * X;
  m.syy = ayy + 2.0 * Y * ay + n * Y * Y;
  m.szz = azz + 2.0 * Z * az + n * Z * Z;
  m.sxy = axy + X * ay + Y * ax + n * X * Y;
  m.sxz = axz + X * az + Z * ax + n * X * Z;
  m.syz = ayz + Y * az + Z * ay + n * Y * Z;
  return m;
}

}  // namespace

BlockGrid initBlocks(const OrganizedCloud& cloud, const SegmentOptions& o) {
  BlockGrid g;
  const int w = cloud.width(), h = cloud.height();
  g.block_size = std::min({o.blockSizeFor(w), w, h});
  g.cols = std::max(1, w / g.block_size);
  g.rows = std::max(1, h / g.block_size);
  const std::size_t nb = static_cast<std::size_t>(g.cols) * g.rows;
  g.status.assign(nb, BlockStatus::kMissingDepth);
  g.moments.assign(nb, PlaneMoments{});
  g.normal.assign(nb, core::Vec3::UnitZ());

  // One chunk per block row: each writes only its own blocks.
  forEachRowChunk(
      g.rows, o.parallel,
      [&](int, int by0, int by1) {
        for (int by = by0; by < by1; ++by) {
          for (int bx = 0; bx < g.cols; ++bx) {
            int u0, u1, v0, v1;
            g.pixelRange(bx, by, u0, u1, v0, v1, w, h);
            const int b = g.index(bx, by);
            const int area = (u1 - u0) * (v1 - v0);
            const int max_invalid = std::min(
                area - 3, static_cast<int>(std::floor(o.block_max_invalid_fraction * area)));
            // The cheap depth-only tests first, on the contiguous z image.
            const int invalid = invalidCount(cloud.z, u0, u1, v0, v1, max_invalid);
            if (invalid > max_invalid) {
              g.status[b] = BlockStatus::kMissingDepth;
              continue;
            }
            if (hasDiscontinuity(cloud.z, u0, u1, v0, v1, o)) {
              g.status[b] = BlockStatus::kDiscontinuous;
              continue;
            }
            const PlaneMoments m = invalid == 0 ? blockMoments<true>(cloud, u0, u1, v0, v1)
                                                : blockMoments<false>(cloud, u0, u1, v0, v1);
            const double z = m.sz / m.n;
            const double mse = m.planeMse();
            if (mse > mseThreshold(z, o.mse_sigma, o.mse_eps_init)) {
              g.status[b] = BlockStatus::kHighMse;
              continue;
            }
            g.status[b] = BlockStatus::kPlanar;
            g.moments[b] = m;
            g.normal[b] = m.normal(mse);
          }
        }
      },
      1);
  return g;
}

}  // namespace tessera::segment
