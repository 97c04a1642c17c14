#pragma once
// First and second moments of a point set and the least-squares plane they define. Moments add,
// so the plane of a union of two regions costs O(1): the core of PEAC's agglomerative merging.
#include <Eigen/Core>

#include "slam/core/se3.h"

namespace tessera::segment {

struct PlaneMoments {
  double n = 0;                                                 ///< number of points
  double sx = 0, sy = 0, sz = 0;                                ///< sums of coordinates, m
  double sxx = 0, sxy = 0, sxz = 0, syy = 0, syz = 0, szz = 0;  ///< sums of products, m^2

  void add(double x, double y, double z) {
    n += 1;
    sx += x, sy += y, sz += z;
    sxx += x * x, sxy += x * y, sxz += x * z, syy += y * y, syz += y * z, szz += z * z;
  }
  /// Takes back one add() of the same point (a pixel that moves to another region).
  void remove(double x, double y, double z) {
    n -= 1;
    sx -= x, sy -= y, sz -= z;
    sxx -= x * x, sxy -= x * y, sxz -= x * z, syy -= y * y, syz -= y * z, szz -= z * z;
  }
  PlaneMoments& operator+=(const PlaneMoments& o) {
    n += o.n;
    sx += o.sx, sy += o.sy, sz += o.sz;
    sxx += o.sxx, sxy += o.sxy, sxz += o.sxz, syy += o.syy, syz += o.syz, szz += o.szz;
    return *this;
  }
  friend PlaneMoments operator+(PlaneMoments a, const PlaneMoments& b) { return a += b; }

  core::Vec3 centroid() const { return core::Vec3(sx, sy, sz) / n; }
  /// Covariance (1/n normalisation), m^2. Requires n > 0.
  core::Mat3 covariance() const;
  /// Mean squared point-to-plane distance of the best-fit plane = the smallest eigenvalue of the
  /// covariance, m^2, without eigenvectors (this is the hot call of the merge loop). 0 for fewer
  /// than 3 points.
  double planeMse() const;
  /// Unit normal of the best-fit plane, toward the camera (n . centroid < 0), from the smallest
  /// eigenvalue `lambda` of the covariance: the largest cross product of two rows of
  /// (C - lambda I). Cheap enough for every merge; fitPlane() gives the full fit.
  core::Vec3 normal(double lambda) const;
};

/// Least-squares plane of a point set.
struct PlaneFit {
  core::Vec3 normal = core::Vec3::UnitZ();     ///< unit, oriented toward the camera: n . c < 0
  double d = 0;                                ///< plane n . x + d = 0, m
  double mse = 0;                              ///< mean squared point-to-plane distance, m^2
  core::Vec3 centroid = core::Vec3::Zero();    ///< m
  core::Mat3 covariance = core::Mat3::Zero();  ///< of the points, m^2
  /// Curvature lambda_min / (lambda_0 + lambda_1 + lambda_2), for diagnostics.
  double curvature = 0;
};

/// Fits the plane. `accurate` uses Eigen's iterative solver (final planes); otherwise Eigen's
/// faster closed-form 3x3 solver (blocks and merged regions). Requires n >= 3.
PlaneFit fitPlane(const PlaneMoments& m, bool accurate = false);

/// Smallest eigenvalue of a symmetric positive semi-definite 3x3 matrix (a covariance), by
/// Newton's method on the characteristic cubic from 0; relative accuracy ~1e-12 when it is well
/// separated from the others, 0 for a singular matrix.
double smallestEigenvalue(const core::Mat3& a);

}  // namespace tessera::segment
