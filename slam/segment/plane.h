#pragma once
// A plane segment of one frame, in the camera frame of that frame.
#include "slam/core/se3.h"

namespace tessera::segment {

/// Hessian normal form: points x on the plane satisfy n . x + d = 0. The normal points toward
/// the camera (n . centroid < 0), hence d = -n . centroid > 0 is the camera's distance to the
/// plane. Later stages (plane association, q(Pi) of eq. 2) rely on this sign convention.
struct Plane {
  core::Vec3 normal = core::Vec3::UnitZ();     ///< unit normal, toward the camera
  double d = 0;                                ///< m, > 0
  int pixels = 0;                              ///< pixels of the segment (label image)
  double mse = 0;                              ///< mean squared point-to-plane distance, m^2
  core::Vec3 centroid = core::Vec3::Zero();    ///< mean of the segment's points, m
  core::Mat3 covariance = core::Mat3::Zero();  ///< of the segment's points (1/n), m^2

  /// Signed point-to-plane distance, m: positive on the camera's side.
  double signedDistance(const core::Vec3& x) const { return normal.dot(x) + d; }
};

}  // namespace tessera::segment
