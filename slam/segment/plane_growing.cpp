#include "slam/segment/plane_growing.h"

#include <vector>

namespace tessera::segment {

int growPlanes(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o,
               GrowthScratch* scratch) {
  GrowthScratch local;
  GrowthScratch& sc = scratch ? *scratch : local;
  const int w = cloud.width(), h = cloud.height();
  cv::Mat& labels = refined.labels;
  const PixelPlaneTests tests = PixelPlaneTests::from(o, w);
  // The last plane a pixel failed for: a frontier touches the same pixel from up to four sides.
  std::vector<int>& failed = sc.failed;
  failed.assign(static_cast<std::size_t>(w) * h, -1);

  // Raw indexing (the images are continuous): the seed scan visits every pixel.
  int* lab = reinterpret_cast<int*>(labels.data);
  const cv::Vec3f* xyz = reinterpret_cast<const cv::Vec3f*>(cloud.xyz.data);
  const float* zs = reinterpret_cast<const float*>(cloud.z.data);
  auto unlabelledValid = [&](int i) { return lab[i] < 0 && zs[i] > 0.0f; };
  // Seeds: the labelled 4-neighbours of the unlabelled valid pixels, in raster order of those
  // (a labelled pixel may enter twice; the second visit finds nothing left to test). Scanning
  // the unlabelled pixels is cheaper than scanning the labelled ones, which are most.
  std::vector<int>& queue = sc.queue;
  queue.clear();
  for (int v = 0; v < h; ++v) {
    for (int u = 0; u < w; ++u) {
      const int i = v * w + u;
      if (!unlabelledValid(i)) continue;
      if (u > 0 && lab[i - 1] >= 0) queue.push_back(i - 1);
      if (u + 1 < w && lab[i + 1] >= 0) queue.push_back(i + 1);
      if (v > 0 && lab[i - w] >= 0) queue.push_back(i - w);
      if (v + 1 < h && lab[i + w] >= 0) queue.push_back(i + w);
    }
  }
  int claimed = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head];
    const int x = i % w, y = i / w;
    const int k = lab[i];
    const RegionPlane& pl = refined.planes[k];
    const int nbr[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& q : nbr) {
      const int qu = q[0], qv = q[1];
      if (qu < 0 || qv < 0 || qu >= w || qv >= h) continue;
      const int j = qv * w + qu;
      if (!unlabelledValid(j)) continue;
      int& f = failed[j];
      if (f == k) continue;
      const cv::Vec3f& p = xyz[j];
      // The distance first: the tangents (four stencil lookups) only for the pixels near it.
      bool fits = tests.near(pl, p);
      if (fits) {
        LocalTangents t;
        t.compute(cloud, qu, qv, tests.stencil);
        fits = tests.agrees(t, pl);
      }
      if (!fits) {
        f = k;
        continue;
      }
      lab[j] = k;
      refined.moments[k].add(p[0], p[1], p[2]);
      queue.push_back(j);
      ++claimed;
    }
  }
  return claimed;
}

}  // namespace tessera::segment
