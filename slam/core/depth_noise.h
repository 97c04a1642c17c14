#pragma once
// The depth-noise model of a structured-light RGB-D camera as the estimator sees it: axial
// standard deviation growing with depth and a lateral (pixel) uncertainty, giving the 3x3
// covariance of a back-projected point. Used to weight 3D keypoint residuals (eq. 2) and, later,
// the geometric residuals of the dense solver.
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"

namespace tessera::core {

struct DepthNoiseModel {
  /// sigma_z(z) = axial_a + axial_b (z - axial_z0)^2, metres: Nguyen, Izadi, Lovell (3DIMPVT
  /// 2012) for the Kinect v1; the same law fits the TUM and 7-Scenes sensors.
  double axial_a = 0.0012;
  double axial_b = 0.0019;
  double axial_z0 = 0.4;
  /// Pixel-position standard deviation of a keypoint or depth sample, px (FAST/ORB corners are
  /// localised to about a pixel at the level they were found; 1 px is the level-0 value).
  double sigma_px = 1.0;

  double axialSigma(double z) const {
    return axial_a + axial_b * (z - axial_z0) * (z - axial_z0);
  }
  /// Covariance of backProject(u, v, z) from independent errors in u, v (sigma_px * scale) and z.
  /// `pixel_scale` > 1 for keypoints detected on coarser pyramid levels.
  Mat3 pointCovariance(const Intrinsics& K, double u, double v, double z,
                       double pixel_scale = 1.0) const {
    Mat3 J;
    J << z / K.fx, 0.0, (u - K.cx) / K.fx, 0.0, z / K.fy, (v - K.cy) / K.fy, 0.0, 0.0, 1.0;
    const double su = sigma_px * pixel_scale, sz = axialSigma(z);
    const Vec3 var(su * su, su * su, sz * sz);
    return J * var.asDiagonal() * J.transpose();
  }
};

}  // namespace tessera::core
