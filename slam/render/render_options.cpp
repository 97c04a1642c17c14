#include "slam/render/render_options.h"

#include <cmath>
#include <string>

#include "slam/core/error.h"

namespace tessera::render {

void RenderOptions::validate() const {
  using core::ParameterError;
  if (!std::isfinite(near_m) || near_m <= 0.0) {
    throw ParameterError("render::RenderOptions: near_m must be > 0, got " +
                         std::to_string(near_m));
  }
  if (!std::isfinite(far_m) || far_m <= near_m) {
    throw ParameterError("render::RenderOptions: far_m must be finite and > near_m (" +
                         std::to_string(near_m) + "), got " + std::to_string(far_m));
  }
  if (!light_direction.allFinite() || light_direction.norm() < 1e-12) {
    throw ParameterError("render::RenderOptions: light_direction must be finite and non-zero");
  }
  if (!std::isfinite(ambient) || ambient < 0.0) {
    throw ParameterError("render::RenderOptions: ambient must be >= 0, got " +
                         std::to_string(ambient));
  }
  if (!std::isfinite(diffuse) || diffuse < 0.0) {
    throw ParameterError("render::RenderOptions: diffuse must be >= 0, got " +
                         std::to_string(diffuse));
  }
}

}  // namespace tessera::render
