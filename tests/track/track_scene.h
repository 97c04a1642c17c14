#pragma once
// Rendered pairs prepared for the stage-5 tests and benchmark: the multi-body scene rendered,
// the current frame segmented (stage 1), both pyramids built, the ground-truth body of every
// current segment, and stage-4-like body priors made from the ground truth.
#include <vector>

#include "slam/segment/frame_segmentation.h"
#include "slam/track/joint_tracker.h"
#include "tests/motion/multibody_scene.h"

namespace tessera::testing {

struct TrackCase {
  MultibodyPair pair;
  segment::FrameSegmentation seg;  ///< of the current frame
  track::FramePyramid prev, cur;
  /// Majority ground-truth body of every current segment (0 static, 1 + k box k, -1 none).
  std::vector<int> gt_body;
  /// Share of the current frame's valid pixels on a box.
  double dynamic_share = 0;

  track::TrackInput input() const;
  /// Body priors from the ground truth: one body per ground-truth body present, its true
  /// egocentric motion perturbed by (dt m, dr deg) along fixed axes, covariance sigma_t / sigma_r.
  track::SegmentPriors priors(double dt = 0.002, double dr = 0.1, double sigma_t = 0.005,
                              double sigma_r_deg = 0.3) const;
  /// Mean gamma over the pixels of the segments of one ground-truth body (pixel weighted).
  double meanGamma(const track::TrackResult& r, int body) const;
};

/// One OSMesa renderer for every test and benchmark of the binary (a context per process).
render::Renderer& sharedRenderer();

TrackCase makeTrackCase(render::Renderer& renderer, const MultibodyScene& scene,
                        const track::TrackOptions& o = {});

/// The two-box scene at rest (twoBoxScene), the camera moving 2 cm and 1 deg.
MultibodyScene staticScene();

/// The room and one large box 1.6 m ahead of the camera covering most of the view; the camera
/// and the box both move (different motions) between the two instants.
MultibodyScene bigBoxScene();

/// Translation error (m) and rotation error (deg) of `a` against `b`.
double translationError(const core::SE3& a, const core::SE3& b);
double rotationErrorDeg(const core::SE3& a, const core::SE3& b);

}  // namespace tessera::testing
