#include "slam/segment/occluded_planes.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "slam/segment/block_merging.h"
#include "slam/segment/plane_thresholds.h"

namespace tessera::segment {

namespace {

// The pixels in front of the joint plane on the line between two pieces must be at least this
// many and this share of the pixels with depth there: the gap is an occlusion.
constexpr int kMinOccluderPixels = 3;
constexpr double kMinOccluderShare = 0.25;

// What the image shows between two pieces along the segment joining their centroids'
// projections (1 px steps), pixels of the two pieces skipped.
struct Between {
  int front = 0;     // in front of the joint plane by more than the tolerance: an occluder
  int on = 0;        // on the plane (within the tolerance)
  int behind = 0;    // behind it: background seen through a gap between two surfaces
  int no_depth = 0;  // no reading (shadows and rims of occluders, absorbing materials)
};

// Pixel coordinates of a camera-frame point, from the cloud's ray slopes (affine in u and v:
// ray_x[u] = (u - cx) / fx), so no intrinsics are needed here.
void toPixel(const OrganizedCloud& cloud, const core::Vec3& p, double& u, double& v) {
  const int w = cloud.width(), h = cloud.height();
  const double sx = (cloud.ray_x[w - 1] - cloud.ray_x[0]) / (w - 1);
  const double sy = (cloud.ray_y[h - 1] - cloud.ray_y[0]) / (h - 1);
  u = (p.x() / p.z() - cloud.ray_x[0]) / sx;
  v = (p.y() / p.z() - cloud.ray_y[0]) / sy;
}

// Classifies one pixel against the joint plane into `r`.
void classify(const OrganizedCloud& cloud, int u, int v, const PlaneFit& plane,
              const SegmentOptions& o, Between& r) {
  const float z = cloud.z.ptr<float>(v)[u];
  if (!(z > 0.0f)) {
    ++r.no_depth;
    return;
  }
  // Depth of the plane along this pixel's ray: z (n . ray) + d = 0.
  const double nr =
      plane.normal.x() * cloud.ray_x[u] + plane.normal.y() * cloud.ray_y[v] + plane.normal.z();
  if (!(nr < 0.0)) {  // the ray does not meet the plane in front of the camera
    ++r.behind;
    return;
  }
  const double zp = -plane.d / nr;
  // The plane's own depth noise (T_mse's sigma(z)), three times: a pixel of the surface itself
  // is "on" it, a box in front of it is not.
  const double tol = 3.0 * (o.mse_sigma * zp * zp + o.mse_eps_init);
  if (z < zp - tol) {
    ++r.front;
  } else if (z > zp + tol) {
    ++r.behind;
  } else {
    ++r.on;
  }
}

// Walks lines from piece a to piece b: the line between their centroids' projections and five
// parallel ones spread over the width both pieces' bounding boxes share across it (so that an
// occluder in front of the middle of a gap does not hide the background above and below it).
// On each line only the pixels between the last pixel of a and the first of b count.
Between lookBetween(const OrganizedCloud& cloud, const cv::Mat& labels, int a, int b,
                    const core::Vec3& ca, const core::Vec3& cb, const cv::Rect& box_a,
                    const cv::Rect& box_b, const PlaneFit& plane, const SegmentOptions& o) {
  Between r;
  double u0, v0, u1, v1;
  toPixel(cloud, ca, u0, v0);
  toPixel(cloud, cb, u1, v1);
  const double du = u1 - u0, dv = v1 - v0, len = std::hypot(du, dv);
  if (!(len > 0.0)) return r;                  // nothing between them to look at
  const double pu = -dv / len, pv = du / len;  // unit normal of the line in the image
  // Extent of a box across the line, relative to the centroid line.
  auto extent = [&](const cv::Rect& box, double& lo, double& hi) {
    lo = 1e9, hi = -1e9;
    for (const double x : {box.x, box.x + box.width - 1}) {
      for (const double y : {box.y, box.y + box.height - 1}) {
        const double t = (x - u0) * pu + (y - v0) * pv;
        lo = std::min(lo, t), hi = std::max(hi, t);
      }
    }
  };
  double lo_a, hi_a, lo_b, hi_b;
  extent(box_a, lo_a, hi_a);
  extent(box_b, lo_b, hi_b);
  const double lo = std::max(lo_a, lo_b), hi = std::min(hi_a, hi_b);
  std::vector<double> offsets{0.0};
  if (hi > lo) {
    for (const double f : {0.1, 0.3, 0.5, 0.7, 0.9}) offsets.push_back(lo + f * (hi - lo));
  }
  const int w = cloud.width(), h = cloud.height();
  const int steps = static_cast<int>(std::ceil(std::max(std::abs(du), std::abs(dv))));
  std::vector<cv::Point> gap;  // the line's pixels after the last one of a so far
  for (const double off : offsets) {
    gap.clear();
    const double su = u0 + off * pu, sv = v0 + off * pv;
    for (int s = 0; s <= steps; ++s) {
      const double t = static_cast<double>(s) / steps;
      const int u = static_cast<int>(std::lround(su + t * du));
      const int v = static_cast<int>(std::lround(sv + t * dv));
      if (u < 0 || v < 0 || u >= w || v >= h) continue;
      const int l = labels.ptr<int>(v)[u];
      if (l == b) break;  // the gap ends at the first pixel of b
      if (l == a) {
        gap.clear();  // ... and starts after the last pixel of a before it
      } else {
        gap.emplace_back(u, v);
      }
    }
    for (const cv::Point& p : gap) classify(cloud, p.x, p.y, plane, o, r);
  }
  return r;
}

// Whether a pixel of region a has a pixel of region b within `r` pixels along its row or column
// (scanning a's pixels inside b's bounding box grown by r).
bool touching(const cv::Mat& labels, int a, int b, const cv::Rect& box_b, int r) {
  const cv::Rect area = (box_b + cv::Size(2 * r, 2 * r)) - cv::Point(r, r);
  const cv::Rect scan = area & cv::Rect(0, 0, labels.cols, labels.rows);
  for (int v = scan.y; v < scan.y + scan.height; ++v) {
    const int* row = labels.ptr<int>(v);
    for (int u = scan.x; u < scan.x + scan.width; ++u) {
      if (row[u] != a) continue;
      for (int k = 1; k <= r; ++k) {
        if ((u + k < labels.cols && row[u + k] == b) || (u - k >= 0 && row[u - k] == b) ||
            (v + k < labels.rows && labels.ptr<int>(v + k)[u] == b) ||
            (v - k >= 0 && labels.ptr<int>(v - k)[u] == b)) {
          return true;
        }
      }
    }
  }
  return false;
}

// Bounding box of every region's pixels (empty for a region without any).
std::vector<cv::Rect> regionBoxes(const cv::Mat& labels, int regions) {
  std::vector<int> u0(regions, labels.cols), v0(regions, labels.rows), u1(regions, -1),
      v1(regions, -1);
  for (int v = 0; v < labels.rows; ++v) {
    const int* row = labels.ptr<int>(v);
    for (int u = 0; u < labels.cols; ++u) {
      const int l = row[u];
      if (l < 0 || l >= regions) continue;
      u0[l] = std::min(u0[l], u), u1[l] = std::max(u1[l], u);
      v0[l] = std::min(v0[l], v), v1[l] = std::max(v1[l], v);
    }
  }
  std::vector<cv::Rect> boxes(static_cast<std::size_t>(regions));
  for (int l = 0; l < regions; ++l) {
    if (u1[l] >= 0) boxes[l] = cv::Rect(u0[l], v0[l], u1[l] - u0[l] + 1, v1[l] - v0[l] + 1);
  }
  return boxes;
}

}  // namespace

int joinOccludedPlanes(const OrganizedCloud& cloud, const SegmentOptions& o,
                       RefinedLabels& refined) {
  if (!o.join_occluded_planes || cloud.width() < 2 || cloud.height() < 2) return 0;
  std::vector<PlaneMoments>& m = refined.moments;
  const int R = static_cast<int>(m.size());
  if (R < 2) return 0;
  // The union must pass the agglomeration's test with the excess-residual part on (k = 3 when
  // the option leaves it off): pieces that are not adjacent have no block-graph evidence of
  // continuity, so two parallel surfaces a centimetre apart must not pass on T_mse alone.
  SegmentOptions join = o;
  if (join.merge_excess_noise_k < 0.0) join.merge_excess_noise_k = 3.0;
  const double merge_cos = cosDeg(o.merge_max_angle_deg);
  std::vector<double> sse(static_cast<std::size_t>(R), 0.0);
  std::vector<core::Vec3> normal(static_cast<std::size_t>(R), core::Vec3::UnitZ());
  auto refit = [&](int i) {
    const std::size_t k = static_cast<std::size_t>(i);
    if (m[k].n < 3) return;
    const double mse = m[k].planeMse();
    sse[k] = m[k].n * mse;
    normal[k] = m[k].normal(mse);
  };
  for (int i = 0; i < R; ++i) refit(i);
  // The refinement leaves 1-3 px seams between planes at VGA: pieces as close as the plane
  // graph's bridge across such seams (plane_graph_max_pixel_gap, 4 px at VGA) touch.
  const int seam_px = o.planeGraphGapFor(cloud.width());
  std::vector<cv::Rect> boxes;  // per region, computed at the first candidate
  // All three rules for regions i and j as they are now. (A region whose moments moved to
  // another one is empty: n = 0, skipped with the ones too small to have a plane.)
  auto joinable = [&](int i, int j) {
    const std::size_t ki = static_cast<std::size_t>(i), kj = static_cast<std::size_t>(j);
    double mse = 0;
    if (!mergeAcceptable(m[ki], sse[ki], normal[ki], m[kj], sse[kj], normal[kj], join, merge_cos,
                         0.0, mse)) {
      return false;
    }
    const PlaneFit plane = fitPlane(m[ki] + m[kj]);
    if (boxes.empty()) boxes = regionBoxes(refined.labels, R);
    const Between btw = lookBetween(cloud, refined.labels, i, j, m[ki].centroid(), m[kj].centroid(),
                                    boxes[ki], boxes[kj], plane, o);
    const int seen = btw.front + btw.on + btw.behind;
    // Background between the pieces: two surfaces, not one seen past an occluder.
    if (btw.behind > o.join_max_behind_share * seen) return false;
    // An occluder between them, or they are two surfaces that merely line up (the faces of
    // two stacked boxes meet at a seam of unlabelled or missing pixels: the GT's two faces,
    // and possibly two motions).
    if (btw.front < kMinOccluderPixels || btw.front < kMinOccluderShare * seen) return false;
    // Mostly without depth between them: nothing says the surface continues.
    if (seen < btw.no_depth) return false;
    // Pieces that touch across a seam were refused by the agglomeration (a crease, a depth
    // step, the edge between two stacked boxes): whatever occludes part of the seam (a hand
    // on the boxes) does not make them one surface. Pieces behind an occluder are apart.
    return !touching(refined.labels, j, i, boxes[ki], seam_px);
  };
  // Whether piece `a` could as well join a region `k` that touches `b` (k and b were refused as
  // one plane across their seam): then which of the two surfaces `a` continues is decided by
  // noise, and the choice flips from frame to frame (two stacked boxes' faces beside a person,
  // the stack's other side behind it). Such a join is not made.
  auto ambiguous = [&](int a, int b) {
    for (int k = 0; k < R; ++k) {
      if (k == a || k == b || m[static_cast<std::size_t>(k)].n < 3) continue;
      if (!touching(refined.labels, k, b, boxes[static_cast<std::size_t>(b)], seam_px)) continue;
      // In the order the main loop would test the pair.
      if (joinable(std::min(a, k), std::max(a, k))) return true;
    }
    return false;
  };
  int joins = 0;
  for (int i = 0; i < R; ++i) {
    const std::size_t ki = static_cast<std::size_t>(i);
    if (m[ki].n < 3) continue;
    for (int j = i + 1; j < R; ++j) {
      const std::size_t kj = static_cast<std::size_t>(j);
      if (m[kj].n < 3 || !joinable(i, j)) continue;
      if (o.join_refuse_ambiguous && (ambiguous(i, j) || ambiguous(j, i))) continue;
      m[ki] = m[ki] + m[kj];
      m[kj] = PlaneMoments{};
      // Relabel now, so that later tests (touching, the walk) see the union as one region.
      for (int v = boxes[kj].y; v < boxes[kj].y + boxes[kj].height; ++v) {
        int* row = refined.labels.ptr<int>(v);
        for (int x = boxes[kj].x; x < boxes[kj].x + boxes[kj].width; ++x) {
          if (row[x] == j) row[x] = i;
        }
      }
      boxes[ki] |= boxes[kj];
      refit(i);
      ++joins;
    }
  }
  return joins;
}

}  // namespace tessera::segment
