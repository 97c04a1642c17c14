#pragma once
// One element of the background map (ElasticFusion / StaticFusion style): a small oriented disc
// of the static world with its colour and how well it has been observed.
#include <Eigen/Core>

namespace tessera::map {

struct Surfel {
  Eigen::Vector3f position;  ///< world frame, m
  Eigen::Vector3f normal;    ///< world frame, unit, toward the cameras that observed it
  float grey = 0.0f;         ///< intensity in [0, 1] (the dense solver's grey)
  float radius = 0.0f;       ///< m: the footprint of the closest pixel that observed it
  float confidence = 0.0f;   ///< summed observation weights
  /// Frame index of creation: an unstable surfel expires unstable_frames after it.
  int first_seen = 0;
};

}  // namespace tessera::map
