#include "tests/motion/synthetic_planes.h"

#include <Eigen/Cholesky>
#include <algorithm>

#include "slam/motion/plane_association.h"

namespace tessera::testing {

core::Vec3 Patch::normal() const {
  core::Vec3 n = axis_u.cross(axis_v).normalized();
  return n.dot(centre) > 0.0 ? -n : n;
}

namespace {

core::Vec3 sampleGaussian(const core::Mat3& cov, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  const core::Vec3 z(g(rng), g(rng), g(rng));
  return Eigen::LLT<core::Mat3>(cov).matrixL() * z;
}

core::Mat3 covarianceAt(const core::Vec3& x) {
  const core::Intrinsics K;
  const core::DepthNoiseModel noise;
  const Eigen::Vector2d uv = K.project(x);
  return noise.pointCovariance(K, uv.x(), uv.y(), x.z());
}

}  // namespace

motion::PlaneObservation syntheticObservation(const Patch& patch, const core::SE3& T, int plane,
                                              const SyntheticOptions& opt, std::mt19937& rng) {
  std::uniform_real_distribution<double> unit(-1.0, 1.0), coin(0.0, 1.0);
  motion::PlaneObservation o;
  o.plane = plane;
  o.pixels = 10000;
  const int outliers = static_cast<int>(std::lround(opt.outlier_fraction * opt.keypoints));
  for (int k = 0; k < opt.keypoints; ++k) {
    const core::Vec3 x = patch.centre + unit(rng) * patch.half_u * patch.axis_u +
                         unit(rng) * patch.half_v * patch.axis_v;
    const core::Vec3 y = T * x;
    const core::Mat3 Cc = covarianceAt(x), Cp = covarianceAt(y);
    const double s2 = opt.noise_scale * opt.noise_scale;
    core::Vec3 cur = x, prev = y;
    if (s2 > 0.0) {
      cur += sampleGaussian(s2 * Cc, rng);
      prev += sampleGaussian(s2 * Cp, rng);
    }
    if (k < outliers) prev = y + 0.3 * core::Vec3(unit(rng), unit(rng), unit(rng));
    o.pairs.push_back(motion::makeKeypointPair(prev, Cp, cur, Cc, T.rotation(), k));
  }
  // Outliers first in the loop, then shuffled so they are not all at the front.
  std::shuffle(o.pairs.begin(), o.pairs.end(), rng);
  if (opt.plane_term) {
    segment::Plane p;
    p.normal = patch.normal();
    p.d = -p.normal.dot(patch.centre);
    p.centroid = patch.centre;
    const segment::Plane q = motion::transformPlane(p, T);
    o.prev_plane = plane;
    o.plane_term = motion::makePlaneTerm(p.normal, p.d, q.normal, q.d);
  }
  o.status = motion::classifyObservation(o, motion::PlaneMotionOptions{});
  return o;
}

segment::RegionGraph graphOf(int nodes, const std::vector<std::pair<int, int>>& edges) {
  segment::RegionGraph g;
  g.nodes = nodes;
  for (const auto& [a, b] : edges)
    g.edges.push_back({std::min(a, b), std::max(a, b), 100, 0.0, 2.0});
  std::sort(g.edges.begin(), g.edges.end(),
            [](const auto& x, const auto& y) { return std::tie(x.a, x.b) < std::tie(y.a, y.b); });
  return g;
}

core::SE3 motionOf(double tx, double ty, double tz, double rx, double ry, double rz) {
  const double k = M_PI / 180.0;
  return core::SE3(core::expSO3(core::Vec3(rx, ry, rz) * k), core::Vec3(tx, ty, tz));
}

double translationError(const core::SE3& a, const core::SE3& b) {
  return (a.translation() - b.translation()).norm();
}

double rotationErrorDeg(const core::SE3& a, const core::SE3& b) {
  // Through the log, not arccos((trace - 1) / 2), which cannot resolve angles below ~1e-6 deg.
  return core::logSO3(a.rotation().transpose() * b.rotation()).norm() * 180.0 / M_PI;
}

}  // namespace tessera::testing
