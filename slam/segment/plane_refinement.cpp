#include "slam/segment/plane_refinement.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "slam/segment/plane_thresholds.h"
#include "slam/segment/row_chunks.h"

namespace tessera::segment {

namespace {

constexpr float kNone = -1.0f;     // a candidate that failed a test
constexpr int kMaxCandidates = 9;  // the regions of a 3x3 block neighbourhood

}  // namespace

Crease creaseBetween(const RegionPlane& a, const RegionPlane& b, const cv::Vec3f& centroid_a,
                     const cv::Vec3f& centroid_b, float max_cos) {
  const float cos_ab = a.nx * b.nx + a.ny * b.ny + a.nz * b.nz;
  if (std::abs(cos_ab) > max_cos) return Crease::kNone;  // nearly parallel: no crease
  // Signed offset of each region's centroid from the other's plane (normals toward the camera):
  // both on the camera's side = a concave crease (a desk's foot on the floor, a room corner),
  // both behind = a convex one (two faces of a box). Mixed: an occlusion, not a crease.
  auto side = [](const RegionPlane& pl, const cv::Vec3f& c) {
    return pl.nx * c[0] + pl.ny * c[1] + pl.nz * c[2] + pl.d;
  };
  const float sa = side(b, centroid_a), sb = side(a, centroid_b);
  if (sa > 0.0f && sb > 0.0f) return Crease::kConcave;
  if (sa < 0.0f && sb < 0.0f) return Crease::kConvex;
  return Crease::kNone;
}

int visibleAtCrease(const RegionPlane& a, const RegionPlane& b, Crease kind, const cv::Vec3f& x) {
  if (kind == Crease::kNone) return -1;
  // Ray parameters of the two planes along the pixel's ray, in units of its measured point:
  // t = -d / (n . x). Facing planes give t > 0; one seen edge-on or from behind is not a crease.
  const float da = a.nx * x[0] + a.ny * x[1] + a.nz * x[2];
  const float db = b.nx * x[0] + b.ny * x[1] + b.nz * x[2];
  if (da >= 0.0f || db >= 0.0f) return -1;
  const float ta = -a.d / da, tb = -b.d / db;
  // Concave: the free space is the intersection of the two half-spaces, so the ray meets the
  // nearer plane first; convex: the solid is, so the ray enters it through the farther one.
  const bool a_first = kind == Crease::kConcave ? ta <= tb : ta >= tb;
  return a_first ? 0 : 1;
}

TangentStencil TangentStencil::from(const SegmentOptions& o, int width) {
  return {static_cast<float>(o.refineTangentPxPerMetreFor(width)),
          static_cast<float>(o.discontinuity_alpha), static_cast<float>(o.discontinuity_beta)};
}

PixelPlaneTests PixelPlaneTests::from(const SegmentOptions& o, int width) {
  const float sin_max = static_cast<float>(std::sin(o.refine_max_angle_deg * M_PI / 180.0));
  return {static_cast<float>(o.refine_sigma), static_cast<float>(o.refine_eps), sin_max * sin_max,
          static_cast<float>(std::cos(o.refine_crease_min_angle_deg * M_PI / 180.0)),
          TangentStencil::from(o, width)};
}

bool LocalTangents::compute(const OrganizedCloud& cloud, int u, int v, const TangentStencil& s) {
  // Raw indexing: this runs for every pixel the refinement tests.
  const int w = cloud.width(), h = cloud.height();
  const cv::Vec3f* c = reinterpret_cast<const cv::Vec3f*>(cloud.xyz.data) + v * w + u;
  const float zc = (*c)[2];
  const int r = std::clamp(static_cast<int>(s.px_per_metre * zc + 0.5f), 1, 16);
  // Both stencil points must lie on the pixel's surface: valid and without a depth jump (the
  // stencil spans r neighbour steps, so the tolerance scales with it).
  const float tol = (s.alpha * zc + s.beta) * static_cast<float>(r);
  auto usable = [&](const cv::Vec3f& p) { return p[2] > 0.0f && std::abs(p[2] - zc) <= tol; };
  has_u = has_v = false;
  if (u >= r && u + r < w) {
    const cv::Vec3f& a = c[r];
    const cv::Vec3f& b = c[-r];
    if (usable(a) && usable(b)) {
      tu = a - b;
      tu2 = tu.dot(tu);
      has_u = tu2 > 0.0f;
    }
  }
  if (v >= r && v + r < h) {
    const cv::Vec3f& a = c[r * w];
    const cv::Vec3f& b = c[-r * w];
    if (usable(a) && usable(b)) {
      tv = a - b;
      tv2 = tv.dot(tv);
      has_v = tv2 > 0.0f;
    }
  }
  return has_u || has_v;
}

bool LocalTangents::consistentWith(float nx, float ny, float nz, float sin2_max) const {
  if (has_u) {
    const float d = nx * tu[0] + ny * tu[1] + nz * tu[2];
    if (d * d > sin2_max * tu2) return false;
  }
  if (has_v) {
    const float d = nx * tv[0] + ny * tv[1] + nz * tv[2];
    if (d * d > sin2_max * tv2) return false;
  }
  return true;
}

RefinedLabels refinePlaneLabels(const OrganizedCloud& cloud, const BlockGrid& g,
                                const BlockClustering& clustering, const SegmentOptions& o) {
  RefinedLabels out;
  refinePlaneLabels(cloud, g, clustering, o, out);
  return out;
}

void refinePlaneLabels(const OrganizedCloud& cloud, const BlockGrid& g,
                       const BlockClustering& clustering, const SegmentOptions& o,
                       RefinedLabels& out) {
  const int w = cloud.width(), h = cloud.height();
  const int count = static_cast<int>(clustering.regions.size());
  out.labels.create(h, w, CV_32SC1);
  out.planes.clear();
  out.planes.reserve(count);
  // Each region's centroid with its plane: the signed offsets of the other regions' centroids
  // decide whether two planes meet at a concave or a convex crease (see creaseBetween).
  std::vector<cv::Vec3f> centroids;
  centroids.reserve(count);
  for (const PlaneMoments& m : clustering.regions) {
    const PlaneFit f = fitPlane(m);
    out.planes.push_back({static_cast<float>(f.normal.x()), static_cast<float>(f.normal.y()),
                          static_cast<float>(f.normal.z()), static_cast<float>(f.d)});
    centroids.emplace_back(static_cast<float>(f.centroid.x()), static_cast<float>(f.centroid.y()),
                           static_cast<float>(f.centroid.z()));
  }
  const std::vector<RegionPlane>& planes = out.planes;
  const bool use_creases = o.refine_crease_min_angle_deg > 0.0;
  const PixelPlaneTests tests = PixelPlaneTests::from(o, w);
  auto regionAt = [&](int bx, int by) {
    if (bx < 0 || by < 0 || bx >= g.cols || by >= g.rows) return -2;  // outside the image
    return clustering.block_region[g.index(bx, by)];
  };
  out.near_plane.assign(static_cast<std::size_t>(g.cols) * g.rows, 0);
  // Per block row: moments of what that row assigned, summed in row order afterwards.
  std::vector<std::vector<PlaneMoments>> partial(g.rows, std::vector<PlaneMoments>(count));

  forEachRowChunk(
      g.rows, o.parallel,
      [&](int, int by0, int by1) {
        for (int by = by0; by < by1; ++by) {
          std::vector<PlaneMoments>& acc = partial[by];
          for (int bx = 0; bx < g.cols; ++bx) {
            const int k = regionAt(bx, by);
            int u0, u1, v0, v1;
            g.pixelRange(bx, by, u0, u1, v0, v1, w, h);
            // Interior blocks keep all their pixels; the image border does not make a block a
            // boundary block (there is nothing to refine against there).
            bool interior = k >= 0;
            constexpr int kSteps[4][2] = {{1, 0}, {-1, 0}, {0, 1}, {0, -1}};
            for (const auto& s : kSteps) {
              const int r = regionAt(bx + s[0], by + s[1]);
              if (r != k && r != -2) interior = false;
            }
            if (interior) {
              for (int v = v0; v < v1; ++v) {
                const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
                int* l = out.labels.ptr<int>(v);
                for (int u = u0; u < u1; ++u) l[u] = p[u][2] > 0.0f ? k : -1;
              }
              acc[k] += g.moments[g.index(bx, by)];
              out.near_plane[g.index(bx, by)] = 1;
              continue;
            }
            for (int v = v0; v < v1; ++v) std::fill_n(out.labels.ptr<int>(v) + u0, u1 - u0, -1);
            // Candidate planes: those of the 3x3 block neighbourhood, in ascending order.
            std::array<int, kMaxCandidates> cand;
            int nc = 0;
            for (int dy = -1; dy <= 1; ++dy) {
              for (int dx = -1; dx <= 1; ++dx) {
                const int r = regionAt(bx + dx, by + dy);
                if (r >= 0 && std::find(cand.begin(), cand.begin() + nc, r) == cand.begin() + nc) {
                  cand[nc++] = r;
                }
              }
            }
            if (nc == 0) continue;
            out.near_plane[g.index(bx, by)] = 1;
            std::sort(cand.begin(), cand.begin() + nc);
            // Which candidate pairs meet at a crease: a property of the pair, so once per block.
            std::array<Crease, kMaxCandidates * kMaxCandidates> crease;
            if (use_creases && nc >= 2) {
              for (int i = 0; i < nc; ++i) {
                for (int j = i + 1; j < nc; ++j) {
                  const Crease c =
                      creaseBetween(planes[cand[i]], planes[cand[j]], centroids[cand[i]],
                                    centroids[cand[j]], tests.crease_cos);
                  crease[static_cast<size_t>(i * kMaxCandidates + j)] =
                      crease[static_cast<size_t>(j * kMaxCandidates + i)] = c;
                }
              }
            }
            if (nc == 1 && cand[0] == k) {
              // Fast path, the common boundary block: its own plane is the only candidate, so
              // the distance test decides alone (see the trusted case below).
              const RegionPlane& pl = planes[k];
              for (int v = v0; v < v1; ++v) {
                const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
                int* l = out.labels.ptr<int>(v);
                for (int u = u0; u < u1; ++u) {
                  const float z = p[u][2];
                  if (z > 0.0f && tests.near(pl, p[u])) {
                    l[u] = k;
                    acc[k].add(p[u][0], p[u][1], z);
                  }
                }
              }
              continue;
            }
            for (int v = v0; v < v1; ++v) {
              const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
              int* l = out.labels.ptr<int>(v);
              for (int u = u0; u < u1; ++u) {
                const float z = p[u][2];
                if (z <= 0.0f) continue;
                const float tol = tests.tolerance(z);
                // Distances to the candidates; those beyond the tolerance are out.
                float dist[kMaxCandidates];
                int ncl = 0;
                for (int i = 0; i < nc; ++i) {
                  const RegionPlane& pl = planes[cand[i]];
                  dist[i] = std::abs(pl.nx * p[u][0] + pl.ny * p[u][1] + pl.nz * z + pl.d);
                  if (dist[i] < tol) {
                    ++ncl;
                  } else {
                    dist[i] = kNone;
                  }
                }
                if (ncl == 0) continue;
                // The nearest plane that passes both tests. When the nearest is the plane of the
                // pixel's own block, the tangent test is skipped: the block passed the MSE test
                // as part of that plane, so a pixel of another surface in it lies within noise
                // of the plane. The tangents (computed once, on demand) guard the pixels of
                // rejected blocks and of other planes' blocks, and an own plane that is only the
                // second choice, where nothing vouches for them.
                //
                // Where the two nearest candidates meet at a crease, distance cannot decide
                // within ~1 sigma of the edge (a point 1 cm up the foot of a desk is 1 cm from
                // the floor); the visible one of the two surfaces along the pixel's ray can, so
                // it is tried first. Nothing is trusted there: a block across a crease passes
                // the MSE test at range without vouching for either side, and the tangents
                // then leave the pixels whose stencil straddles the edge to the super-pixels.
                // (Trusting the crease's choice in its own block: straddling planes on
                // `sitting` 25 -> 11 instead of 13, but normal errors +0.01-0.06 deg.)
                int crease_first = -1;
                if (use_creases && ncl >= 2) {
                  int a = -1, b = -1;
                  for (int i = 0; i < nc; ++i) {
                    if (dist[i] == kNone) continue;
                    if (a < 0 || dist[i] < dist[a]) {
                      b = a;
                      a = i;
                    } else if (b < 0 || dist[i] < dist[b]) {
                      b = i;
                    }
                  }
                  const int w_ab =
                      visibleAtCrease(planes[cand[a]], planes[cand[b]],
                                      crease[static_cast<size_t>(a * kMaxCandidates + b)], p[u]);
                  if (w_ab >= 0) crease_first = w_ab == 0 ? a : b;
                }
                LocalTangents t;
                bool have_tangents = false;
                for (int round = 0; round < ncl; ++round) {
                  int best = -1;
                  if (round == 0 && crease_first >= 0) {
                    best = crease_first;
                  } else {
                    for (int i = 0; i < nc; ++i) {
                      if (dist[i] != kNone && (best < 0 || dist[i] < dist[best])) best = i;
                    }
                  }
                  const RegionPlane& pl = planes[cand[best]];
                  const bool trusted = round == 0 && crease_first < 0 && cand[best] == k;
                  if (!trusted && !have_tangents) {
                    t.compute(cloud, u, v, tests.stencil);
                    have_tangents = true;
                  }
                  if (trusted || tests.agrees(t, pl)) {
                    l[u] = cand[best];
                    acc[cand[best]].add(p[u][0], p[u][1], z);
                    break;
                  }
                  dist[best] = kNone;
                }
              }
            }
          }
        }
      },
      1);
  out.moments.assign(count, PlaneMoments{});
  for (const auto& row : partial) {
    for (int k = 0; k < count; ++k) out.moments[k] += row[k];
  }
}

std::vector<Plane> finalizePlanes(RefinedLabels& refined, int min_pixels, bool parallel) {
  const int count = static_cast<int>(refined.moments.size());
  const std::vector<PlaneMoments>& total = refined.moments;
  std::vector<int> order;
  for (int k = 0; k < count; ++k) {
    if (total[k].n >= std::max(3, min_pixels)) order.push_back(k);
  }
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return total[a].n > total[b].n; });
  std::vector<int> remap(count, -1);
  std::vector<Plane> planes;
  bool identity = static_cast<int>(order.size()) == count;
  for (std::size_t i = 0; i < order.size(); ++i) {
    remap[order[i]] = static_cast<int>(i);
    identity = identity && order[i] == static_cast<int>(i);
    const PlaneMoments& m = total[order[i]];
    const PlaneFit f = fitPlane(m, /*accurate=*/true);
    Plane pl;
    pl.normal = f.normal;
    pl.d = f.d;
    pl.pixels = static_cast<int>(m.n);
    pl.mse = f.mse;
    pl.centroid = f.centroid;
    pl.covariance = f.covariance;
    planes.push_back(pl);
  }
  if (!identity) remapPlaneLabels(refined.labels, remap, parallel);
  return planes;
}

void remapPlaneLabels(cv::Mat& labels, const std::vector<int>& remap, bool parallel) {
  forEachRowChunk(labels.rows, parallel, [&](int, int v0, int v1) {
    for (int v = v0; v < v1; ++v) {
      int* l = labels.ptr<int>(v);
      for (int u = 0; u < labels.cols; ++u) {
        if (l[u] >= 0) l[u] = remap[static_cast<std::size_t>(l[u])];
      }
    }
  });
}

}  // namespace tessera::segment
