#include "slam/segment/crease_borders.h"

#include <algorithm>

#include "slam/segment/row_chunks.h"

namespace tessera::segment {

int sweepCreaseBorders(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o,
                       CreaseSweepScratch* scratch) {
  if (!o.refine_crease_sweep || o.refine_crease_min_angle_deg <= 0.0) return 0;
  const int w = cloud.width(), h = cloud.height();
  const int count = static_cast<int>(refined.planes.size());
  const std::vector<RegionPlane>& planes = refined.planes;
  std::vector<PlaneMoments>& moments = refined.moments;
  const PixelPlaneTests tests = PixelPlaneTests::from(o, w);
  // The crease kind of every pair of planes, from their refined centroids (before any move).
  // Only planes that are already planes (at least min_plane_pixels) take part: a region below
  // it is dropped by finalizePlanes, and feeding it from its neighbours across creases would
  // make planes of it.
  const double min_pixels = std::max(3, o.minPlanePixelsFor(w, h));
  std::vector<cv::Vec3f> centroid(count);
  for (int k = 0; k < count; ++k) {
    if (moments[k].n < min_pixels) continue;
    const core::Vec3 c = moments[k].centroid();
    centroid[k] =
        cv::Vec3f(static_cast<float>(c.x()), static_cast<float>(c.y()), static_cast<float>(c.z()));
  }
  std::vector<Crease> kind(static_cast<std::size_t>(count) * count, Crease::kNone);
  bool any_crease = false;
  for (int a = 0; a < count; ++a) {
    for (int b = a + 1; b < count; ++b) {
      if (moments[a].n < min_pixels || moments[b].n < min_pixels) continue;
      const Crease c =
          creaseBetween(planes[a], planes[b], centroid[a], centroid[b], tests.crease_cos);
      kind[static_cast<std::size_t>(a) * count + b] =
          kind[static_cast<std::size_t>(b) * count + a] = c;
      any_crease = any_crease || c != Crease::kNone;
    }
  }
  if (!any_crease) return 0;
  auto creaseOf = [&](int a, int b) { return kind[static_cast<std::size_t>(a) * count + b]; };

  const cv::Vec3f* xyz = reinterpret_cast<const cv::Vec3f*>(cloud.xyz.data);
  int* labels = reinterpret_cast<int*>(refined.labels.data);
  CreaseSweepScratch local;
  CreaseSweepScratch& sc = scratch ? *scratch : local;
  std::vector<int>& queue = sc.queue;
  queue.clear();
  // Seeds in raster order: every 4-neighbour pair of pixels of two planes that meet at a
  // crease, both ways (each pair is found once, from its left or upper pixel). Row chunks in
  // parallel, concatenated in chunk order (row_chunks.h): the same queue for any thread count.
  std::vector<std::vector<int>>& chunk_seeds = sc.chunk_seeds;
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
    if (!(x[2] > 0.0f) || !tests.near(planes[b], x)) continue;
    if (visibleAtCrease(planes[a], planes[b], c, x) != 1) continue;
    const int u = p % w, v = p / w;
    // At a convex edge (two faces of a box) the moved pixel must also pass the tangent test:
    // the reference plane of a merged stack face is a compromise whose crease line can sit a
    // few pixels off, and without the test the sweep took box faces' rims (long-loop: recall
    // 0.849 -> 0.839). At a concave one (a room corner) the tangents straddle the corner,
    // which is the case the sweep is for, so the ray decides alone there.
    if (c == Crease::kConvex) {
      LocalTangents t;
      if (t.compute(cloud, u, v, tests.stencil) && !tests.agrees(t, planes[b])) continue;
    }
    labels[p] = b;
    moments[a].remove(x[0], x[1], x[2]);
    moments[b].add(x[0], x[1], x[2]);
    ++moved;
    constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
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
