#pragma once
// Flatness check of extracted planes (ours, not PEAC's). PEAC accepts a region when its
// plane-fit MSE is below a depth-dependent noise threshold; at 2-4 m Kinect noise is 1-3 cm, so a
// person's torso (curvature radius 0.3-0.7 m), a thigh or a bin passes as a "plane" over a few
// thousand pixels. Their residual is not noise, though: it is a bulge that a quadric explains. We
// fit r = a s^2 + b s t + c t^2 + d s + e t + f to the point-to-plane residuals in the plane's own
// frame (s, t along its in-plane axes) and drop planes whose largest principal curvature and
// explained bulge are both above documented limits; their pixels return to the non-planar set
// (super-pixels), which is where the method wants non-rigid, non-planar surfaces.
#include <opencv2/core.hpp>
#include <vector>

#include "slam/segment/organized_cloud.h"
#include "slam/segment/plane.h"
#include "slam/segment/segment_options.h"

namespace tessera::segment {

/// Quadric fit of one plane's pixels.
struct PlaneBulge {
  double curvature = 0;  ///< largest |principal curvature| of the quadric, 1/m
  double bulge = 0;      ///< RMS the quadric explains beyond the plane, sqrt(mse - mse_quad), m
  int samples = 0;       ///< pixels used (every `flat_sample_step`-th row and column)
};

/// Fits the quadric of every plane in `labels` (CV_32SC1, index into `planes`, -1 elsewhere) on
/// every `step`-th row and column. Deterministic for any thread count.
std::vector<PlaneBulge> measurePlaneBulges(const OrganizedCloud& cloud, const cv::Mat& labels,
                                           const std::vector<Plane>& planes, int step,
                                           bool parallel);

/// True when SegmentOptions' flatness limits call the plane curved.
bool isCurved(const PlaneBulge& b, const SegmentOptions& o);

/// Drops the curved planes: their pixels get label -1, the others are renumbered in their order
/// (largest first stays largest first). Returns the number dropped. No-op when
/// `o.flat_max_curvature` <= 0.
int dropCurvedPlanes(const OrganizedCloud& cloud, const SegmentOptions& o,
                     std::vector<Plane>& planes, cv::Mat& labels);

}  // namespace tessera::segment
