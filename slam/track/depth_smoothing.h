#pragma once
// The finest level's depth denoised by symmetric pair means (TrackOptions::depth_smooth_radius).
//
// Why: Kinect-class depth is disparity quantised (1/8 px steps: 1.3 cm at 2 m with a 7.5 cm
// baseline), so a slanted surface is a staircase of flat terraces. On a terrace the central
// difference is 0 and the whole slope sits at the steps; the geometric term's Gauss-Newton
// system then gives the pixels next to a step, which carry the frame-to-frame change, less
// leverage than the terraces, and the finest level's optimum underestimates the motion
// (dense-static, rendered `static`, converged: -0.95 mm of 4.5 mm per frame along the optical
// axis; 7-Scenes kitchen 0-299 converged ATE 6.44 cm against 3.71 at the default 3 iterations).
// Coarser levels average 4^l samples and do not show it. docs/track.md "Session 21".
//
// How: each valid pixel becomes the mean of itself and of every pair (p + d, p - d) in the
// (2r+1)^2 window whose two samples are valid and whose second difference |z(p+d) + z(p-d) -
// 2 z(p)| is within the merge tolerance (abs + rel z(p)). A pair's mean is exact on any plane,
// so slopes survive at any angle and a window cut by an edge stays unbiased (both halves of a
// pair go together); a pair straddling an occlusion edge or a crease is left out. Invalid
// pixels stay invalid and are never averaged in.
//
// Only the alignment sees it (FramePyramid::alignmentLevel): the gamma step judges residuals
// against the raw sensor's noise (denoised, the static residuals shrink 2-6x and slow movers
// fell below kb).
#include <opencv2/core.hpp>

namespace tessera::track {

/// `depth` CV_32FC1 metres, 0 = invalid; radius 0 returns a copy. Same bits for any thread
/// count (every output pixel is computed on its own). Throws core::ParameterError on another
/// type or a negative radius.
cv::Mat smoothDepthPairs(const cv::Mat& depth, int radius, double tolerance_abs,
                         double tolerance_rel);

}  // namespace tessera::track
