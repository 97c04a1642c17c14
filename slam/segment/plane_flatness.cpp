#include "slam/segment/plane_flatness.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "slam/segment/plane_refinement.h"
#include "slam/segment/row_chunks.h"

namespace tessera::segment {
namespace {

// Normal equations of the quadric in (s, t): features [s^2, st, t^2, s, t, 1] (upper triangle
// of the 6x6 Gram matrix), their products with the residual r, and sum r^2.
struct QuadricSums {
  Eigen::Matrix<double, 6, 6> ata = Eigen::Matrix<double, 6, 6>::Zero();
  Eigen::Matrix<double, 6, 1> atr = Eigen::Matrix<double, 6, 1>::Zero();
  double rr = 0;
  int n = 0;

  void add(double s, double t, double r) {
    const double f[6] = {s * s, s * t, t * t, s, t, 1.0};
    for (int i = 0; i < 6; ++i) {
      for (int j = i; j < 6; ++j) ata(i, j) += f[i] * f[j];
      atr(i) += f[i] * r;
    }
    rr += r * r;
    ++n;
  }
  QuadricSums& operator+=(const QuadricSums& o) {
    ata += o.ata;
    atr += o.atr;
    rr += o.rr;
    n += o.n;
    return *this;
  }
};

// The plane's frame: origin at the centroid, normal n and any orthonormal in-plane axes e1, e2
// (the quadric's curvatures and explained residual do not depend on their rotation).
struct PlaneFrame {
  Eigen::Vector3d c, e1, e2, n;
};

PlaneFrame frameOf(const Plane& p) {
  PlaneFrame f;
  f.c = p.centroid;
  f.n = p.normal;
  f.e1 = f.n.unitOrthogonal();
  f.e2 = f.n.cross(f.e1);
  return f;
}

}  // namespace

std::vector<PlaneBulge> measurePlaneBulges(const OrganizedCloud& cloud, const cv::Mat& labels,
                                           const std::vector<Plane>& planes, int step,
                                           bool parallel) {
  const int count = static_cast<int>(planes.size());
  std::vector<PlaneBulge> out(count);
  if (count == 0) return out;
  std::vector<PlaneFrame> frames;
  frames.reserve(count);
  for (const Plane& p : planes) frames.push_back(frameOf(p));
  step = std::max(1, step);
  // Chunks of sampled rows; each chunk sums into its own slot, slots are reduced in order.
  const int sampled_rows = (labels.rows + step - 1) / step;
  std::vector<std::vector<QuadricSums>> partial(rowChunkCount(sampled_rows),
                                                std::vector<QuadricSums>(count));
  forEachRowChunk(sampled_rows, parallel, [&](int chunk, int r0, int r1) {
    std::vector<QuadricSums>& acc = partial[chunk];
    for (int rs = r0; rs < r1; ++rs) {
      const int v = rs * step;
      const int* l = labels.ptr<int>(v);
      const cv::Vec3f* p = cloud.xyz.ptr<cv::Vec3f>(v);
      for (int u = 0; u < labels.cols; u += step) {
        const int k = l[u];
        if (k < 0 || k >= count) continue;
        const PlaneFrame& f = frames[k];
        const Eigen::Vector3d x = Eigen::Vector3d(p[u][0], p[u][1], p[u][2]) - f.c;
        acc[k].add(f.e1.dot(x), f.e2.dot(x), f.n.dot(x));
      }
    }
  });
  std::vector<QuadricSums> total(count);
  for (const auto& chunk : partial) {
    for (int k = 0; k < count; ++k) total[k] += chunk[k];
  }
  for (int k = 0; k < count; ++k) {
    QuadricSums& q = total[k];
    out[k].samples = q.n;
    if (q.n < 12) continue;
    const Eigen::Matrix<double, 6, 6> a = q.ata.selfadjointView<Eigen::Upper>();
    const Eigen::LDLT<Eigen::Matrix<double, 6, 6>> ldlt(a);
    if (ldlt.info() != Eigen::Success) continue;
    const Eigen::Matrix<double, 6, 1> beta = ldlt.solve(q.atr);
    if (!beta.allFinite()) continue;
    // What the least-squares quadric explains of r'r is beta' A' r.
    out[k].bulge = std::sqrt(std::clamp(beta.dot(q.atr), 0.0, q.rr) / q.n);
    // Hessian of a s^2 + b s t + c t^2: [[2a, b], [b, 2c]]; eigenvalues m +- sqrt(h^2 + b^2).
    const double m = beta(0) + beta(2), h = beta(0) - beta(2);
    out[k].curvature = std::abs(m) + std::sqrt(h * h + beta(1) * beta(1));
  }
  return out;
}

bool isCurved(const PlaneBulge& b, const SegmentOptions& o) {
  return o.flat_max_curvature > 0.0 && b.curvature > o.flat_max_curvature &&
         b.bulge > o.flat_min_bulge;
}

int dropCurvedPlanes(const OrganizedCloud& cloud, const SegmentOptions& o,
                     std::vector<Plane>& planes, cv::Mat& labels) {
  if (o.flat_max_curvature <= 0.0 || planes.empty()) return 0;
  const std::vector<PlaneBulge> bulges =
      measurePlaneBulges(cloud, labels, planes, o.flatSampleStepFor(labels.cols), o.parallel);
  std::vector<int> remap(planes.size(), -1);
  std::vector<Plane> kept;
  for (std::size_t k = 0; k < planes.size(); ++k) {
    if (isCurved(bulges[k], o)) continue;
    remap[k] = static_cast<int>(kept.size());
    kept.push_back(planes[k]);
  }
  const int dropped = static_cast<int>(planes.size() - kept.size());
  if (dropped == 0) return 0;
  planes.swap(kept);
  remapPlaneLabels(labels, remap, o.parallel);
  return dropped;
}

}  // namespace tessera::segment
