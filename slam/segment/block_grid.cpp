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

// Moments of a block's valid points from the z image alone: with x = kx[u] z and y = ky[v] z,
// every second moment is a per-row sum of z, z^2, kx z, kx z^2 or kx^2 z^2 times a power of the
// row's ky. Five contiguous sums per pixel instead of ten on interleaved points, and invalid
// pixels (z = 0) contribute nothing by themselves. Double precision, so that the covariance
// (second moment minus squared mean) keeps its ~1e-6 m^2 digits at z ~ 3 m.
PlaneMoments blockMoments(const OrganizedCloud& cloud, int u0, int u1, int v0, int v1, int valid) {
  const float* kx = cloud.ray_x.data();
  double sx = 0, sy = 0, sz = 0, sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;
  for (int v = v0; v < v1; ++v) {
    const float* zr = cloud.z.ptr<float>(v);
    double z1 = 0, z2 = 0, kz1 = 0, kz2 = 0, kkz2 = 0;
    for (int u = u0; u < u1; ++u) {
      const double z = zr[u], kz = static_cast<double>(kx[u]) * z;
      z1 += z;
      z2 += z * z;
      kz1 += kz;
      kz2 += kz * z;
      kkz2 += kz * kz;
    }
    const double ky = cloud.ray_y[v];
    sx += kz1;
    sy += ky * z1;
    sz += z1;
    sxx += kkz2;
    sxy += ky * kz2;
    sxz += kz2;
    syy += ky * ky * z2;
    syz += ky * z2;
    szz += z2;
  }
  PlaneMoments m;
  m.n = valid;
  m.sx = sx, m.sy = sy, m.sz = sz;
  m.sxx = sxx, m.sxy = sxy, m.sxz = sxz, m.syy = syy, m.syz = syz, m.szz = szz;
  return m;
}

}  // namespace

BlockGrid initBlocks(const OrganizedCloud& cloud, const SegmentOptions& o) {
  BlockGrid g;
  initBlocks(cloud, o, g);
  return g;
}

void initBlocks(const OrganizedCloud& cloud, const SegmentOptions& o, BlockGrid& g) {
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
            const PlaneMoments m = blockMoments(cloud, u0, u1, v0, v1, area - invalid);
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
}

}  // namespace tessera::segment
