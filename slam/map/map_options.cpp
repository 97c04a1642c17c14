#include "slam/map/map_options.h"

#include <string>

#include "slam/core/error.h"

namespace tessera::map {

void MapOptions::validate() const {
  auto need = [](bool ok, const char* what) {
    if (!ok) throw core::ParameterError(std::string("MapOptions.") + what);
  };
  need(max_depth > 0.0, "max_depth must be > 0");
  need(radial_sigma > 0.0, "radial_sigma must be > 0");
  need(min_static_weight >= 0.0 && min_static_weight <= 1.0, "min_static_weight must be in [0, 1]");
  need(stable_confidence >= 0.0, "stable_confidence must be >= 0");
  need(unstable_frames >= 1, "unstable_frames must be >= 1");
  need(association_min > 0.0 && association_sigmas >= 0.0,
       "association_min must be > 0 and association_sigmas >= 0");
  need(association_angle_deg > 0.0 && association_angle_deg <= 90.0,
       "association_angle_deg must be in (0, 90]");
  need(free_space_min > 0.0 && free_space_sigmas >= 0.0 && free_space_penalty >= 0.0,
       "free_space_min must be > 0, free_space_sigmas and free_space_penalty >= 0");
  need(refine_iterations >= 0, "refine_iterations must be >= 0");
  need(refine_photometric_scale >= 0.0, "refine_photometric_scale must be >= 0");
  need(refine_frame_weight >= 0.0, "refine_frame_weight must be >= 0");
  need(keyframe_max_frames >= -1,
       "keyframe_max_frames must be >= -1 (0: off, -1: the variant's choice)");
  need(keyframe_denoised >= -1 && keyframe_denoised <= 1,
       "keyframe_denoised must be -1 (the variant's choice), 0 or 1");
  need(min_model_coverage >= 0.0 && min_model_coverage <= 1.0,
       "min_model_coverage must be in [0, 1]");
  need(max_correction_translation > 0.0 && max_correction_rotation_deg > 0.0,
       "max_correction_translation and max_correction_rotation_deg must be > 0");
  need(veto_min_coverage >= 0.0 && veto_min_coverage <= 1.0 && veto_min_inliers >= 0.0 &&
           veto_min_inliers <= 1.0 && veto_sigmas > 0.0,
       "veto_min_coverage and veto_min_inliers must be in [0, 1], veto_sigmas > 0");
  need(veto_confidence == -1.0 || veto_confidence >= 0.0, "veto_confidence must be -1 or >= 0");
  need(keyframe_veto_ratio >= 0.0, "keyframe_veto_ratio must be >= 0");
  need(dynamic_kb >= 0.0 && dynamic_min_sigmas >= 0.0,
       "dynamic_kb and dynamic_min_sigmas must be >= 0");
  need(max_splat_pixels >= 0 && max_splat_pixels <= 8, "max_splat_pixels must be in [0, 8]");
}

}  // namespace tessera::map
