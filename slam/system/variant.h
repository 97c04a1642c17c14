#pragma once
// The method variants `tessera run --variant` compares (the columns of the paper's tables plus
// the static-world baselines a user would pick instead). docs/run.md describes each.
#include <string>
#include <vector>

namespace tessera::system {

enum class Variant {
  kOurs,           ///< full pipeline without odometry: a constant-velocity model is the prior
  kOursPrior,      ///< full pipeline with the odometry prior (the paper's ours*)
  kPriorOnly,      ///< the odometry prior itself (the paper's MP)
  kDenseStatic,    ///< the same dense alignment with every gamma = 1 (static world)
  kSfLike,         ///< residual-based gamma on super-pixels only (a StaticFusion analogue)
  kOpenCvRgbd,     ///< cv::rgbd::RgbdOdometry, frame to frame
  kOpenCvRgbdIcp,  ///< cv::rgbd::RgbdICPOdometry, frame to frame
};

/// "ours", "ours-prior", "prior-only", "dense-static", "sf-like", "opencv-rgbd",
/// "opencv-rgbdicp".
std::string variantName(Variant v);
/// Inverse of variantName; throws core::ParameterError listing the valid names.
Variant parseVariant(const std::string& name);
const std::vector<std::string>& variantNames();

/// The variant reads the odometry prior (ours-prior, prior-only).
bool variantNeedsPrior(Variant v);
/// The variant runs stage 1 (planes and/or super-pixels).
bool variantSegments(Variant v);
/// The variant runs stages 2-4 (features, plane association, multimotion).
bool variantUsesMultimotion(Variant v);
/// The variant runs the dense joint solver of slam/track.
bool variantUsesDenseSolver(Variant v);

}  // namespace tessera::system
