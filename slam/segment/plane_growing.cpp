#include "slam/segment/plane_growing.h"

#include <cmath>
#include <vector>

namespace tessera::segment {

int growPlanes(const OrganizedCloud& cloud, RefinedLabels& refined, const SegmentOptions& o) {
  const int w = cloud.width(), h = cloud.height();
  cv::Mat& labels = refined.labels;
  const float sigma = static_cast<float>(o.refine_sigma);
  const float eps = static_cast<float>(o.refine_eps);
  const float sin_max = static_cast<float>(std::sin(o.refine_max_angle_deg * M_PI / 180.0));
  const float sin2_max = sin_max * sin_max;
  const float radius = static_cast<float>(o.refineTangentPxPerMetreFor(w));
  // The last plane a pixel failed for: a frontier touches the same pixel from up to four sides.
  cv::Mat failed(h, w, CV_32SC1, cv::Scalar(-1));

  auto unlabelledValid = [&](int u, int v) {
    return labels.ptr<int>(v)[u] < 0 && cloud.xyz.ptr<cv::Vec3f>(v)[u][2] > 0.0f;
  };
  // Seeds: labelled pixels with an unlabelled valid 4-neighbour, in raster order.
  std::vector<int> queue;
  for (int v = 0; v < h; ++v) {
    const int* l = labels.ptr<int>(v);
    for (int u = 0; u < w; ++u) {
      if (l[u] < 0) continue;
      if ((u > 0 && unlabelledValid(u - 1, v)) || (u + 1 < w && unlabelledValid(u + 1, v)) ||
          (v > 0 && unlabelledValid(u, v - 1)) || (v + 1 < h && unlabelledValid(u, v + 1))) {
        queue.push_back(v * w + u);
      }
    }
  }
  int claimed = 0;
  for (std::size_t head = 0; head < queue.size(); ++head) {
    const int i = queue[head];
    const int x = i % w, y = i / w;
    const int k = labels.ptr<int>(y)[x];
    const RegionPlane& pl = refined.planes[k];
    const int nbr[4][2] = {{x - 1, y}, {x + 1, y}, {x, y - 1}, {x, y + 1}};
    for (const auto& q : nbr) {
      const int qu = q[0], qv = q[1];
      if (qu < 0 || qv < 0 || qu >= w || qv >= h || !unlabelledValid(qu, qv)) continue;
      int& f = failed.ptr<int>(qv)[qu];
      if (f == k) continue;
      const cv::Vec3f& p = cloud.at(qu, qv);
      const float tol = sigma * p[2] * p[2] + eps;
      LocalTangents t;
      t.compute(cloud, qu, qv, radius, o);
      if (pl.distance(p) >= tol || !t.consistentWith(pl.nx, pl.ny, pl.nz, sin2_max)) {
        f = k;
        continue;
      }
      labels.ptr<int>(qv)[qu] = k;
      refined.moments[k].add(p[0], p[1], p[2]);
      queue.push_back(qv * w + qu);
      ++claimed;
    }
  }
  return claimed;
}

}  // namespace tessera::segment
