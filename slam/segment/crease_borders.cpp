#include "slam/segment/crease_borders.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

#include "slam/segment/row_chunks.h"

namespace tessera::segment {

int sweepCreaseBorders(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o,
                       CreaseSweepScratch* scratch) {
  if (!o.refine_crease_sweep || o.refine_crease_min_angle_deg <= 0.0) return 0;
  const int w = cloud.width(), h = cloud.height();
  const int count = static_cast<int>(refined.planes.size());
  if (count < 2) return 0;
  const std::vector<RegionPlane>& planes = refined.planes;
  std::vector<PlaneMoments>& moments = refined.moments;
  const float crease_cos =
      static_cast<float>(std::cos(o.refine_crease_min_angle_deg * M_PI / 180.0));
  // The crease kind of every pair, from the regions' refined centroids (before any move).
  std::vector<Crease> kind(static_cast<std::size_t>(count) * count, Crease::kNone);
  std::vector<cv::Vec3f> centroid(count, cv::Vec3f(0, 0, 0));
  std::vector<bool> present(count, false);
  // Only planes that are already planes (at least min_plane_pixels) take pixels: a region below
  // it is dropped by finalizePlanes, and feeding it from its neighbours across creases would
  // turn facets of people (faceted capsules, creases between them) into planes.
  const double min_pixels = o.minPlanePixelsFor(w, h);
  for (int k = 0; k < count; ++k) {
    if (moments[k].n < std::max(3.0, min_pixels)) continue;
    const core::Vec3 c = moments[k].centroid();
    centroid[k] =
        cv::Vec3f(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()));
    present[k] = true;
  }
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) {
      if (!present[a] || !present[b]) continue;
      const Crease c = creaseBetween(planes[a], planes[b], centroid[a], centroid[b], crease_cos);
      kind[static_cast<std::size_t>(a) * count + b] =
          kind[static_cast<std::size_t>(b) * count + a] = c;
    }
  }
  auto creaseOf = [&](int a, int b) { return kind[static_cast<std::size_t>(a) * count + b]; };

  const TangentStencil stencil = TangentStencil::from(o, w);
  const float sin_refine = static_cast<float>(std::sin(o.refine_max_angle_deg * M_PI / 180.0));
  const float sin2_refine = sin_refine * sin_refine;
  const float sigma = static_cast<float>(o.refine_sigma);
  const float eps = static_cast<float>(o.refine_eps);
  const cv::Vec3f* xyz = reinterpret_cast<const cv::Vec3f*>(cloud.xyz.data);
  int* labels = reinterpret_cast<int*>(refined.labels.data);
  CreaseSweepScratch local;
  std::vector<int>& queue = (scratch ? *scratch : local).queue;
  queue.clear();
  constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
  bool any_crease = false;
  for (const Crease c : kind) any_crease = any_crease || c != Crease::kNone;
  if (!any_crease) return 0;
  // Seeds in raster order: every 4-neighbour pair of pixels of two planes that meet at a
  // crease, both ways (each pair is found once, from its left or upper pixel). Row chunks in
  // parallel, concatenated in chunk order (row_chunks.h): the same queue for any thread count.
  std::vector<std::vector<int>>& chunk_seeds = (scratch ? *scratch : local).chunk_seeds;
  chunk_seeds.resize(static_cast<std::size_t>(rowChunkCount(h)));
  forEachRowChunk(h, o.parallel, [&](int chunk, int v0, int v1) {
    std::vector<int>& out = chunk_seeds[static_cast<std::size_t>(chunk)];
    out.clear();
    auto seed = [&](int p, int q) {
      const int a = labels[p], b = labels[q];
      if (a == b || a < 0 || b < 0 || creaseOf(a, b) == Crease::kNone) return;
      out.push_back(p);
      out.push_back(b);
      out.push_back(q);
      out.push_back(a);
    };
    for (int v = v0; v < v1; ++v) {
      const int* row = labels + static_cast<std::size_t>(v) * w;
      const int* below = v + 1 < h ? row + w : nullptr;
      // Runs of 8 equal labels (nearly all of the image) are skipped with one vectorised test.
      int u = 0;
      for (; u + 8 < w; u += 8) {
        int diff = 0;
        for (int k = 0; k < 8; ++k) diff |= row[u + k] ^ row[u + k + 1];
        if (below) {
          for (int k = 0; k < 8; ++k) diff |= row[u + k] ^ below[u + k];
        }
        if (diff == 0) continue;
        for (int k = u; k < u + 8; ++k) {
          if (row[k] != row[k + 1]) seed(v * w + k, v * w + k + 1);
          if (below && row[k] != below[k]) seed(v * w + k, v * w + k + w);
        }
      }
      for (; u < w; ++u) {
        const int p = v * w + u;
        if (u + 1 < w && row[u] != row[u + 1]) seed(p, p + 1);
        if (below && row[u] != below[u]) seed(p, p + w);
      }
    }
  });
  for (const std::vector<int>& c : chunk_seeds) queue.insert(queue.end(), c.begin(), c.end());
  int moved = 0;
  for (std::size_t head = 0; head < queue.size(); head += 2) {
    const int p = queue[head], b = queue[head + 1];
    const int a = labels[p];
    if (a < 0 || a == b) continue;
    const Crease c = creaseOf(a, b);
    if (c == Crease::kNone) continue;
    const cv::Vec3f& x = xyz[p];
    const float z = x[2];
    if (!(z > 0.0f) || planes[b].distance(x) >= sigma * z * z + eps) continue;
    if (visibleAtCrease(planes[a], planes[b], c, x) != 1) continue;
    // At a convex edge (two faces of a box) the moved pixel must also pass the tangent test:
    // the reference plane of a merged stack face is a compromise whose crease line can sit a
    // few pixels off, and without the test the sweep took box faces' rims (long-loop: recall
    // 0.849 -> 0.839). At a concave one (a room corner) the tangents straddle the corner,
    // which is the case the sweep is for, so the ray decides alone there.
    if (c == Crease::kConvex) {
      LocalTangents t;
      if (t.compute(cloud, p % w, p / w, stencil) &&
          !t.consistentWith(planes[b].nx, planes[b].ny, planes[b].nz, sin2_refine)) {
        continue;
      }
    }
    labels[p] = b;
    moments[a].remove(x[0], x[1], x[2]);
    moments[b].add(x[0], x[1], x[2]);
    ++moved;
    const int u = p % w, v = p / w;
    for (const auto& s : kSteps) {
      const int uu = u + s[0], vv = v + s[1];
      if (uu < 0 || vv < 0 || uu >= w || vv >= h) continue;
      if (labels[vv * w + uu] == a) {
        queue.push_back(vv * w + uu);
        queue.push_back(b);
      }
    }
  }
  return moved;
}

}  // namespace tessera::segment
