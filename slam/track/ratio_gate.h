#pragma once
// Whether G_p's claim on a plane stands (TrackOptions::ratio_gates_rho and
// ratio_min_discrimination). G_p says a plane moves with its rigid body's keypoint prior T_b
// rather than with the camera's xi_c; the plane's own pixels check that claim through the
// log-likelihood ratio of their residuals under xi_c and under T_b (`ratio`, per pixel in E^
// units: > 0 when T_b explains them better). That check is only as good as the pixels' power
// to tell the two motions apart (`discrimination`: the mean robust cost of the per-pixel
// difference of the two residuals): a box side sliding along itself has the same depth under
// both motions and little texture, so its ratio is noise around 0, and on the real kitchen 40 %
// of the static planes whose biased keypoint bodies disagree have a ratio above 0, mostly just
// above, by chance. Such a plane is judged by its body instead: the ratio pooled over all of
// the body's planes' pixels (`body_ratio`), which must then favour T_b clearly (> threshold).
// The tracker applies it at the finest level only (docs/track.md "Session 22").
#include <cmath>

namespace tessera::track {

/// True when G_p's disagreement stays on the plane. NaN ratio (no body prior or no residual
/// under one of the motions): the claim stands unchecked. threshold <= 0: the plane's own ratio
/// alone decides (ratio > 0), as before the discrimination check.
inline bool ratioGateKeepsClaim(double ratio, double discrimination, double body_ratio,
                                double threshold) {
  if (std::isnan(ratio)) return true;
  if (threshold > 0.0 && discrimination < threshold) return body_ratio > threshold;
  return ratio > 0.0;
}

}  // namespace tessera::track
