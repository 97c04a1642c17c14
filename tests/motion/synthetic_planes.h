#pragma once
// Synthetic plane observations for the unit tests of the motion stage: keypoints sampled on a
// rectangular patch in the current camera frame, moved by a known egocentric motion, with the
// depth-noise model's Gaussian noise and optional gross outliers. Exact control over geometry,
// motion, counts and noise, which rendered frames do not give.
#include <random>
#include <utility>
#include <vector>

#include "slam/core/depth_noise.h"
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/motion/plane_observations.h"
#include "slam/segment/region_graph.h"

namespace tessera::testing {

/// A rectangle centre +- half_u axis_u +- half_v axis_v in the current camera frame.
struct Patch {
  core::Vec3 centre = core::Vec3(0, 0, 2);
  core::Vec3 axis_u = core::Vec3::UnitX();
  core::Vec3 axis_v = core::Vec3::UnitY();
  double half_u = 0.3;  ///< m
  double half_v = 0.3;  ///< m
  /// Unit normal toward the camera (the segmentation's convention).
  core::Vec3 normal() const;
};

struct SyntheticOptions {
  int keypoints = 40;
  double outlier_fraction = 0.0;  ///< replaced by a point up to 0.3 m from the true one
  double noise_scale = 1.0;       ///< of the depth-noise model's standard deviations
  bool plane_term = true;         ///< the plane has an associated previous plane
};

/// The observation of `patch` (plane index `plane`) moving by egocentric motion T (current ->
/// previous camera frame). Status from the default PlaneMotionOptions.
motion::PlaneObservation syntheticObservation(const Patch& patch, const core::SE3& T, int plane,
                                              const SyntheticOptions& options, std::mt19937& rng);

/// A plane graph with `nodes` nodes and the given edges (border 100 each).
segment::RegionGraph graphOf(int nodes, const std::vector<std::pair<int, int>>& edges);

/// exp of a twist given as translation in metres and rotation vector in degrees.
core::SE3 motionOf(double tx, double ty, double tz, double rx_deg, double ry_deg, double rz_deg);

/// Translation distance and rotation angle (deg) between two motions.
double translationError(const core::SE3& a, const core::SE3& b);
double rotationErrorDeg(const core::SE3& a, const core::SE3& b);

}  // namespace tessera::testing
