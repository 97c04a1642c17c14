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
// A plane that can judge keeps the claim only when its ratio exceeds `margin`: on real data no
// single motion is the truth for every surface (depth distortion, unregistered depth), so a
// static plane's pixels prefer some other motion than xi_c by a little, and a biased keypoint
// body can sit there by chance. How much is measured in the frame itself (ownMotionMargin): the
// static planes' own dense motions (stage 3) against xi_c on their pixels, 0.06 E^ at the median
// on the 7-Scenes kitchen, <= 0.01 on the renders; a moving box's body explains its confirming
// faces by ~1 E^. The tracker applies the check and the margin at the finest level only
// (docs/track.md "Session 22", "Session 23").
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "slam/core/weighted_quantile.h"

namespace tessera::track {

/// True when G_p's disagreement stays on the plane. NaN ratio (no body prior or no residual
/// under one of the motions): the claim stands unchecked. threshold <= 0: the plane's own ratio
/// alone decides (ratio > margin; the tracker passes margin 0 then, the gate before session 22).
inline bool ratioGateKeepsClaim(double ratio, double discrimination, double body_ratio,
                                double threshold, double margin = 0.0) {
  if (std::isnan(ratio)) return true;
  if (threshold > 0.0 && discrimination < threshold) return body_ratio > threshold;
  return ratio > margin;
}

/// The margin above: the pixel-weighted `quantile` (in [0, 1]) of `samples`, the own-motion
/// ratios (value, pixels) of the planes labelled static, floored at 0 (an own motion explains its
/// plane at least as well as xi_c up to noise). 0 without samples; NaN values are left out.
inline double ownMotionMargin(std::vector<std::pair<double, double>> samples, double quantile) {
  return std::max(0.0, core::weightedQuantile(std::move(samples), quantile).value_or(0.0));
}

}  // namespace tessera::track
