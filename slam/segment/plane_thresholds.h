#pragma once
// The depth-dependent tolerances of the plane extractor, in one place so that block
// initialisation, merging and refinement cannot drift apart. All lengths in metres.
#include <algorithm>
#include <cmath>

#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// T_mse(z) = (sigma z^2 + eps)^2, m^2: PEAC's test on the mean squared plane-fit residual.
inline double mseThreshold(double z, double sigma, double eps) {
  const double s = sigma * z * z + eps;
  return s * s;
}

/// T_dz(z) = alpha |z| + beta: the largest depth step between 4-neighbours on one surface.
inline double discontinuityThreshold(double z, const SegmentOptions& o) {
  return o.discontinuity_alpha * std::abs(z) + o.discontinuity_beta;
}

/// Cosine of the largest normal angle between adjacent blocks at initialisation, interpolated
/// linearly in depth between the near and the far angle.
inline double initAngleCos(double z, const SegmentOptions& o) {
  const double t =
      std::clamp((z - o.init_depth_near) / (o.init_depth_far - o.init_depth_near), 0.0, 1.0);
  const double deg = o.init_angle_near_deg + t * (o.init_angle_far_deg - o.init_angle_near_deg);
  return std::cos(deg * M_PI / 180.0);
}

inline double cosDeg(double deg) { return std::cos(deg * M_PI / 180.0); }

}  // namespace tessera::segment
