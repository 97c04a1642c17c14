#pragma once
// Stage 6's map of the static background (METHOD.md): surfels fused from the static pixels of
// every tracked frame, predictions rendered at a camera pose for the frame-to-model refinement,
// and a PLY export of the reconstruction.
//
//   map::SurfelMap m(options, noise);
//   m.fuse(level, T_world_cam, static_weight, frame);   // after the pose of `frame` is final
//   map::Prediction p = m.render(T_world_cam, K_level);  // stable surfels only
//
// Every pass runs in fixed stripes (track::forEachStripe) and every pixel sees its surfels in
// creation order, new surfels are appended row-major: the map and its predictions are the same
// bits for any thread count, and the same as a serial pass would give. Fusion and prediction
// work at the dense solver's finest level (QVGA at VGA input): the refinement aligns that level.
#include <opencv2/core.hpp>
#include <string>
#include <vector>

#include "slam/core/depth_noise.h"
#include "slam/core/intrinsics.h"
#include "slam/core/se3.h"
#include "slam/map/map_options.h"
#include "slam/map/surfel.h"
#include "slam/track/frame_pyramid.h"

namespace tessera::map {

/// A rendered view of the map.
struct Prediction {
  cv::Mat grey;   ///< CV_32FC1 in [0, 1], 0 where nothing was rendered
  cv::Mat depth;  ///< CV_32FC1 metres along the optical axis, 0 = nothing rendered
  int valid = 0;  ///< pixels with a rendered depth
};

/// What one fusion did (for run statistics and tests).
struct FusionStats {
  int fused = 0;    ///< pixels merged into an existing surfel
  int created = 0;  ///< new surfels
  int freed = 0;    ///< surfels removed by free-space violations
  int expired = 0;  ///< unstable surfels removed for age
};

class SurfelMap {
 public:
  /// Throws core::ParameterError for invalid options.
  explicit SurfelMap(const MapOptions& options = {}, const core::DepthNoiseModel& noise = {});

  /// Fuses the pixels of `level` (a dense-solver pyramid level of the frame, at camera pose
  /// T_world_cam) whose `static_weight` (CV_32FC1 of the level's size, gamma in [0, 1]) is at
  /// least options.min_static_weight, then removes free-space violators and expired unstable
  /// surfels. Throws core::ParameterError when the weight image's size or type is wrong.
  FusionStats fuse(const track::PyramidLevel& level, const core::SE3& T_world_cam,
                   const cv::Mat& static_weight, int frame);

  /// The stable surfels seen from T_world_cam with intrinsics K (its width x height is the
  /// prediction's size): nearest surface per pixel, depth from the ray's intersection with the
  /// surfel's disc plane. min_confidence >= 0 renders every surfel of at least that confidence
  /// instead (MapOptions::veto_confidence).
  Prediction render(const core::SE3& T_world_cam, const core::Intrinsics& K,
                    double min_confidence = -1.0) const;

  const std::vector<Surfel>& surfels() const { return surfels_; }
  int stableCount() const;
  const MapOptions& options() const { return options_; }

  /// Writes the stable surfels as a binary little-endian PLY (x y z nx ny nz red green blue
  /// radius confidence), atomically. Throws core::InputError naming the path on failure.
  void writePly(const std::string& path) const;

 private:
  bool stable(const Surfel& s) const { return s.confidence >= options_.stable_confidence; }
  MapOptions options_;
  core::DepthNoiseModel noise_;
  std::vector<Surfel> surfels_;
};

}  // namespace tessera::map
