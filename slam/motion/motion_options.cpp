#include "slam/motion/motion_options.h"

#include <cmath>

#include "slam/core/error.h"

namespace tessera::motion {

void FeatureOptions::validate() const {
  if (max_features < 1 || levels < 1 || !(scale_factor > 1.0) || grid_cols < 1 || grid_rows < 1) {
    throw core::ParameterError(
        "FeatureOptions: max_features, levels, grid_cols, grid_rows must be >= 1 and "
        "scale_factor > 1");
  }
  if (!(plane_depth_sigma >= 0.0) || !std::isfinite(plane_depth_sigma)) {
    throw core::ParameterError("FeatureOptions: plane_depth_sigma must be >= 0 (0: off)");
  }
  if (!(plane_depth_gate >= 0.0)) {
    throw core::ParameterError("FeatureOptions: plane_depth_gate must be >= 0 (0: off)");
  }
}

}  // namespace tessera::motion
