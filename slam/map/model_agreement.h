#pragma once
// How well each segment of the current frame agrees with the map's prediction at the refined
// motion: the share of its pixels that land on the model, and of those, the share whose depth
// residual is within the sensor noise. Stage 5 judges a segment against the previous frame
// only; a surface that agrees with a map fused over many frames is static whatever one frame's
// residual says (MapOptions::static_veto), while a box that moved since it was fused no longer
// agrees with its old surfels. Against a keyframe (a real frame up to keyframe_max_frames back)
// the same numbers say whether a segment stage 5 calls dynamic sits where the static
// background says it should (MapOptions::keyframe_veto_ratio).
#include <opencv2/core.hpp>
#include <vector>

#include "slam/core/se3.h"
#include "slam/map/map_options.h"
#include "slam/track/frame_pyramid.h"
#include "slam/track/track_options.h"

namespace tessera::map {

struct SegmentAgreement {
  int pixels = 0;            ///< valid pixels of the segment at the level
  double coverage = 0.0;     ///< share of them with a model depth where they land
  double inliers = 0.0;      ///< share of the covered ones with |depth residual| < gate sigmas
  double mean_sigmas = 0.0;  ///< mean |depth residual| of the covered ones, in sigmas
  /// Mean |intensity residual| of the covered ones with an intensity residual, in sigmas,
  /// each capped at kPhotometricCapSigmas (one occluded pixel must not decide the mean).
  double mean_photometric_sigmas = 0.0;
};
inline constexpr double kPhotometricCapSigmas = 5.0;

/// `labels`: CV_32SC1 segment index per level pixel (-1 none), `segments` their count;
/// `gate_sigmas` in units of the depth noise (pre-weights without their temporal part).
std::vector<SegmentAgreement> segmentAgreement(const track::PyramidLevel& model,
                                               const track::PyramidLevel& cur,
                                               const cv::Mat& labels, int segments,
                                               const core::SE3& T_prev_cur, double gate_sigmas,
                                               const track::TrackOptions& o);

/// MapOptions::static_veto: gamma := thr for the segments with gamma < thr of which at least
/// veto_min_coverage land on the prediction and at least veto_min_inliers of those agree with
/// it. True when a gamma changed. `agree` and `gamma` are indexed by segment. Does nothing
/// with static_veto off.
bool applyStaticVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o, double thr,
                     std::vector<double>& gamma);

/// MapOptions::dynamic_kb: gamma := 0 for the segments with gamma >= thr of which at least
/// veto_min_coverage land on the prediction with a mean |depth residual| above
/// max(dynamic_kb x the mean over all covered pixels, dynamic_min_sigmas). True when a gamma
/// changed. Does nothing with dynamic_kb 0.
bool applyDynamicVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o, double thr,
                      std::vector<double>& gamma);

/// MapOptions::keyframe_veto_ratio, with `agree` measured against the keyframe: gamma := thr for
/// the segments with gamma < thr of which at least veto_min_coverage land on the keyframe and
/// whose mean |depth| and mean |intensity| residuals are both below keyframe_veto_ratio x the
/// reference, the pixel-weighted (covered pixels) median over the segments with gamma >= thr
/// and that coverage. A channel whose reference is not positive (no such segment, no intensity
/// residuals) is not judged; with neither, nothing is. Returns the segments changed, ascending.
/// Does nothing with keyframe_veto_ratio 0.
std::vector<int> applyKeyframeVeto(const std::vector<SegmentAgreement>& agree, const MapOptions& o,
                                   double thr, std::vector<double>& gamma);

}  // namespace tessera::map
