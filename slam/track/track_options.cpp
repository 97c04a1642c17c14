#include "slam/track/track_options.h"

#include <yaml-cpp/yaml.h>

#include <cmath>
#include <functional>
#include <map>

#include "slam/core/error.h"
#include "slam/core/yaml_options.h"

namespace tessera::track {

// Every field once: (type, name). fromYaml, fromJson, toJson and operator== all use this list,
// so a new field cannot be forgotten by one of them.
#define TESSERA_TRACK_OPTION_FIELDS(X)        \
  X(int, pyramid_levels)                      \
  X(int, finest_width)                        \
  X(double, grey_blur_sigma)                  \
  X(bool, estimate_exposure_gain)             \
  X(int, exposure_gain_level)                 \
  X(double, exposure_gain_max_gradient)       \
  X(double, depth_merge_abs)                  \
  X(double, depth_merge_rel)                  \
  X(int, depth_smooth_radius)                 \
  X(double, min_depth)                        \
  X(double, max_depth)                        \
  X(int, iterations_per_level)                \
  X(int, max_irls_iterations)                 \
  X(int, finest_max_irls_iterations)          \
  X(double, convergence_translation)          \
  X(double, convergence_rotation)             \
  X(double, gamma_settle)                     \
  X(double, min_valid_share)                  \
  X(double, cauchy_c_factor)                  \
  X(double, photometric_weight)               \
  X(double, intensity_sigma)                  \
  X(double, intensity_grad_weight)            \
  X(double, depth_grad_weight)                \
  X(double, intensity_temporal_weight)        \
  X(double, depth_temporal_weight)            \
  X(double, depth_noise_a)                    \
  X(double, depth_noise_b)                    \
  X(double, depth_noise_z0)                   \
  X(int, noise_reference_block)               \
  X(double, noise_scale_exponent)             \
  X(bool, estimate_gamma)                     \
  X(double, static_threshold)                 \
  X(double, kb)                               \
  X(bool, reference_median)                   \
  X(double, noise_floor_sigmas)               \
  X(double, lambda_np)                        \
  X(double, lambda_reg)                       \
  X(double, smoothness_reference_translation) \
  X(double, gamma_softness)                   \
  X(int, gamma_max_sweeps)                    \
  X(double, gamma_tolerance)                  \
  X(double, lambda_p)                         \
  X(double, prior_chi2)                       \
  X(double, prior_agreement_reward)           \
  X(double, reliable_agreement_reward)        \
  X(double, reliable_plane_residual_weight)   \
  X(bool, ratio_gates_rho)                    \
  X(double, ratio_min_discrimination)         \
  X(bool, initial_from_bodies)                \
  X(bool, initial_from_dense_bodies)          \
  X(bool, body_covariance_calibrated)         \
  X(int, initial_select_level)                \
  X(double, initial_prior_gate)               \
  X(double, restart_static_share)             \
  X(double, restart_min_static_share)         \
  X(double, restart_gate)                     \
  X(int, restart_max_solves)                  \
  X(double, temporal_decay)                   \
  X(double, temporal_clamp)                   \
  X(bool, temporal_static_only)               \
  X(double, superpixel_kb)                    \
  X(double, ratio_margin_quantile)            \
  X(double, history_weight)                   \
  X(double, history_chi2)                     \
  X(double, history_reward)                   \
  X(int, history_min_frames)                  \
  X(int, history_window)                      \
  X(double, history_sigma_floor)              \
  X(double, body_sigma_floor_translation)     \
  X(double, body_sigma_floor_rotation_deg)    \
  X(double, body_sigma_unknown_translation)   \
  X(double, body_sigma_unknown_rotation_deg)  \
  X(double, lambda_prior)                     \
  X(double, prior_translation_scale)          \
  X(double, prior_rotation_scale_deg)         \
  X(double, prior_huber)

namespace {

void require(bool ok, const char* field, const char* what) {
  if (!ok) throw core::ParameterError(std::string("TrackOptions.") + field + " " + what);
}
bool positive(double v) { return std::isfinite(v) && v > 0.0; }
bool nonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

using YamlSetter = std::function<void(TrackOptions&, const YAML::Node&)>;
using JsonSetter = std::function<void(TrackOptions&, const nlohmann::json&)>;

const std::map<std::string, YamlSetter>& yamlSetters() {
  static const std::map<std::string, YamlSetter> m = {
#define X(type, name) {#name, [](TrackOptions& o, const YAML::Node& n) { o.name = n.as<type>(); }},
      TESSERA_TRACK_OPTION_FIELDS(X)
#undef X
  };
  return m;
}

const std::map<std::string, JsonSetter>& jsonSetters() {
  static const std::map<std::string, JsonSetter> m = {
#define X(type, name) \
  {#name, [](TrackOptions& o, const nlohmann::json& n) { o.name = n.get<type>(); }},
      TESSERA_TRACK_OPTION_FIELDS(X)
#undef X
  };
  return m;
}

}  // namespace

void TrackOptions::validate() const {
  require(pyramid_levels >= 1 && pyramid_levels <= 8, "pyramid_levels", "must be in [1, 8]");
  require(finest_width >= 16, "finest_width", "must be >= 16 px");
  require(std::isfinite(grey_blur_sigma), "grey_blur_sigma", "must be finite (< 0: automatic)");
  require(exposure_gain_level >= 0, "exposure_gain_level", "must be >= 0");
  require(positive(exposure_gain_max_gradient), "exposure_gain_max_gradient", "must be positive");
  require(nonNegative(depth_merge_abs), "depth_merge_abs", "must be non-negative");
  require(nonNegative(depth_merge_rel), "depth_merge_rel", "must be non-negative");
  require(nonNegative(min_depth), "min_depth", "must be non-negative");
  require(positive(max_depth) && max_depth > min_depth, "max_depth", "must exceed min_depth");
  require(iterations_per_level >= 1, "iterations_per_level", "must be >= 1");
  require(max_irls_iterations >= 1, "max_irls_iterations", "must be >= 1");
  require(depth_smooth_radius >= 0 && depth_smooth_radius <= 16, "depth_smooth_radius",
          "must be in [0, 16]");
  require(finest_max_irls_iterations >= 1, "finest_max_irls_iterations", "must be >= 1");
  require(nonNegative(convergence_translation), "convergence_translation", "must be non-negative");
  require(nonNegative(convergence_rotation), "convergence_rotation", "must be non-negative");
  require(nonNegative(gamma_settle), "gamma_settle", "must be non-negative");
  require(std::isfinite(min_valid_share) && min_valid_share >= 0.0 && min_valid_share < 1.0,
          "min_valid_share", "must be in [0, 1)");
  require(positive(cauchy_c_factor), "cauchy_c_factor", "must be positive");
  require(nonNegative(photometric_weight), "photometric_weight", "must be non-negative");
  require(positive(intensity_sigma), "intensity_sigma", "must be positive");
  require(nonNegative(intensity_grad_weight), "intensity_grad_weight", "must be non-negative");
  require(nonNegative(depth_grad_weight), "depth_grad_weight", "must be non-negative");
  require(nonNegative(intensity_temporal_weight), "intensity_temporal_weight",
          "must be non-negative");
  require(nonNegative(depth_temporal_weight), "depth_temporal_weight", "must be non-negative");
  require(positive(depth_noise_a), "depth_noise_a", "must be positive");
  require(nonNegative(depth_noise_b), "depth_noise_b", "must be non-negative");
  require(std::isfinite(depth_noise_z0), "depth_noise_z0", "must be finite");
  require(noise_reference_block >= 1, "noise_reference_block", "must be >= 1");
  require(std::isfinite(noise_scale_exponent) && noise_scale_exponent >= 0.0,
          "noise_scale_exponent", "must be finite and non-negative");
  require(std::isfinite(static_threshold) && static_threshold > 0.0 && static_threshold < 1.0,
          "static_threshold", "must be in (0, 1)");
  require(positive(kb), "kb", "must be positive");
  require(nonNegative(noise_floor_sigmas), "noise_floor_sigmas", "must be non-negative");
  require(nonNegative(lambda_np), "lambda_np", "must be non-negative");
  require(nonNegative(lambda_reg), "lambda_reg", "must be non-negative");
  require(nonNegative(smoothness_reference_translation), "smoothness_reference_translation",
          "must be non-negative");
  require(positive(gamma_softness), "gamma_softness",
          "must be positive (it makes the gamma step strictly convex)");
  require(gamma_max_sweeps >= 1, "gamma_max_sweeps", "must be >= 1");
  require(nonNegative(gamma_tolerance), "gamma_tolerance", "must be non-negative");
  require(nonNegative(lambda_p), "lambda_p", "must be non-negative");
  require(positive(prior_chi2), "prior_chi2", "must be positive");
  require(nonNegative(prior_agreement_reward), "prior_agreement_reward", "must be non-negative");
  require(nonNegative(reliable_agreement_reward), "reliable_agreement_reward",
          "must be non-negative");
  require(nonNegative(reliable_plane_residual_weight), "reliable_plane_residual_weight",
          "must be non-negative");
  require(nonNegative(ratio_min_discrimination), "ratio_min_discrimination",
          "must be non-negative");
  require(ratio_margin_quantile >= 0.0 && ratio_margin_quantile <= 1.0, "ratio_margin_quantile",
          "must be in [0, 1] (0: off)");
  require(initial_select_level >= 0, "initial_select_level", "must be >= 0");
  require(positive(initial_prior_gate), "initial_prior_gate", "must be positive");
  require(restart_static_share >= 0.0 && restart_static_share <= 1.0, "restart_static_share",
          "must be in [0, 1]");
  require(restart_min_static_share >= 0.0 && restart_min_static_share <= 1.0,
          "restart_min_static_share", "must be in [0, 1]");
  require(positive(restart_gate), "restart_gate", "must be positive");
  require(restart_max_solves >= 0, "restart_max_solves", "must be non-negative");
  require(nonNegative(temporal_decay) && temporal_decay < 1.0, "temporal_decay",
          "must be in [0, 1) (0: off)");
  require(positive(temporal_clamp), "temporal_clamp", "must be positive");
  require(nonNegative(superpixel_kb), "superpixel_kb", "must be non-negative (0: kb)");
  require(nonNegative(history_weight), "history_weight", "must be non-negative (0: off)");
  require(positive(history_chi2), "history_chi2", "must be positive");
  require(nonNegative(history_reward), "history_reward", "must be non-negative");
  require(history_window >= 1, "history_window", "must be >= 1");
  require(history_min_frames >= 1 && history_min_frames <= history_window, "history_min_frames",
          "must be in [1, history_window]");
  require(positive(history_sigma_floor), "history_sigma_floor", "must be positive");
  require(positive(body_sigma_floor_translation), "body_sigma_floor_translation",
          "must be positive");
  require(positive(body_sigma_floor_rotation_deg), "body_sigma_floor_rotation_deg",
          "must be positive");
  require(positive(body_sigma_unknown_translation), "body_sigma_unknown_translation",
          "must be positive");
  require(positive(body_sigma_unknown_rotation_deg), "body_sigma_unknown_rotation_deg",
          "must be positive");
  require(nonNegative(lambda_prior), "lambda_prior", "must be non-negative");
  require(positive(prior_translation_scale), "prior_translation_scale", "must be positive");
  require(positive(prior_rotation_scale_deg), "prior_rotation_scale_deg", "must be positive");
  require(positive(prior_huber), "prior_huber", "must be positive");
}

TrackOptions TrackOptions::fromYaml(const std::string& path) {
  TrackOptions o;
  core::applyYamlFields(path, core::loadYamlMap(path, "TrackOptions"), yamlSetters(),
                        "TrackOptions", o);
  core::validateLoaded(path, o);
  return o;
}

TrackOptions TrackOptions::fromJson(const nlohmann::json& j, const std::string& where) {
  TrackOptions o;
  if (j.is_null()) return o;
  if (!j.is_object()) throw core::InputError(where, "expected an object of TrackOptions fields");
  for (auto it = j.begin(); it != j.end(); ++it) {
    const auto s = jsonSetters().find(it.key());
    if (s == jsonSetters().end()) {
      throw core::InputError(where, "unknown TrackOptions field '" + it.key() + "'");
    }
    try {
      s->second(o, it.value());
    } catch (const nlohmann::json::exception& e) {
      throw core::InputError(where, "bad value for '" + it.key() + "': " + e.what());
    }
  }
  try {
    o.validate();
  } catch (const core::ParameterError& e) {
    throw core::InputError(where, e.what());
  }
  return o;
}

nlohmann::json TrackOptions::toJson() const {
  nlohmann::json j;
#define X(type, name) j[#name] = name;
  TESSERA_TRACK_OPTION_FIELDS(X)
#undef X
  return j;
}

bool operator==(const TrackOptions& a, const TrackOptions& b) {
#define X(type, name) \
  if (a.name != b.name) return false;
  TESSERA_TRACK_OPTION_FIELDS(X)
#undef X
  return true;
}

}  // namespace tessera::track
